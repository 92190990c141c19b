#include "kernels/mesh_validation.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <map>
#include <numeric>
#include <string>

#include <Eigen/Geometry>

#include "kernels/errors.h"
#include "kernels/halfedge_mesh.h"
#include "kernels/union_find.h"

namespace rsym {
namespace {

std::string face_name(int f) { return "face " + std::to_string(f); }



double face_area(const TriangleMesh& mesh, int f) {
  const Eigen::Vector3d a = mesh.vertices.row(mesh.faces(f, 0));
  const Eigen::Vector3d b = mesh.vertices.row(mesh.faces(f, 1));
  const Eigen::Vector3d c = mesh.vertices.row(mesh.faces(f, 2));
  return 0.5 * (b - a).cross(c - a).norm();
}

}  // namespace

MeshValidationResult validate_and_orient(const TriangleMesh& input,
                                         const MeshValidationOptions& options) {
  const int num_v = input.num_vertices();
  const int num_f = input.num_faces();
  if (num_v == 0) throw InvalidInputException("the mesh has no vertices");
  if (num_f == 0) throw InvalidInputException("the mesh has no faces");

  for (int v = 0; v < num_v; ++v) {
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(input.vertices(v, c))) {
        throw InvalidInputException("vertex " + std::to_string(v) +
                                    " has a non-finite coordinate (" +
                                    std::to_string(input.vertices(v, c)) + ")");
      }
    }
  }
  for (int f = 0; f < num_f; ++f) {
    for (int c = 0; c < 3; ++c) {
      const int v = input.faces(f, c);
      if (v < 0 || v >= num_v) {
        throw InvalidInputException(face_name(f) + " refers to vertex " + std::to_string(v) +
                                    " but the mesh has " + std::to_string(num_v) +
                                    " vertices");
      }
    }
    const int a = input.faces(f, 0), b = input.faces(f, 1), c = input.faces(f, 2);
    if (a == b || b == c || a == c) {
      throw InvalidInputException(face_name(f) + " has a repeated corner (vertices " +
                                  std::to_string(a) + " " + std::to_string(b) + " " +
                                  std::to_string(c) + ")");
    }
  }

  // Areas: zero total area first (the more telling message when everything is degenerate).
  double total_area = 0, total_edge = 0;
  std::vector<double> area(num_f);
  for (int f = 0; f < num_f; ++f) {
    area[f] = face_area(input, f);
    total_area += area[f];
    for (int c = 0; c < 3; ++c) {
      total_edge += (input.vertices.row(input.faces(f, c)) -
                     input.vertices.row(input.faces(f, (c + 1) % 3))).norm();
    }
  }
  if (!(total_area > 0)) throw InvalidInputException("the surface has zero total area");
  const double mean_edge = total_edge / (3.0 * num_f);
  const double min_area = options.zero_area_fraction * mean_edge * mean_edge;
  int zero_area_faces = 0, first_zero_area = -1;
  for (int f = 0; f < num_f; ++f) {
    if (area[f] <= min_area) {
      if (first_zero_area < 0) first_zero_area = f;
      ++zero_area_faces;
    }
  }
  if (zero_area_faces > 0) {
    throw InvalidInputException(std::to_string(zero_area_faces) +
                                " face(s) have zero area (first: " + face_name(first_zero_area) +
                                ")");
  }

  // Undirected edges: corner halfedges (3 f + c, from corner c to corner c + 1) sorted by
  // key; more than two faces on an edge is fatal.
  const int num_h = 3 * num_f;
  auto tail = [&](int h) { return input.faces(h / 3, h % 3); };
  auto head = [&](int h) { return input.faces(h / 3, (h % 3 + 1) % 3); };
  const std::vector<KeyedHalfedge> edges = halfedges_by_edge(input);

  // Orientation: faces across a shared edge must traverse it in opposite directions. A
  // union-find with parity tells whether some flips make every pair agree.
  std::vector<int> parent(num_f), parity_to_parent(num_f, 0);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int, int&)> root_with_parity = [&](int f, int& parity) {
    parity = 0;
    int r = f;
    while (parent[r] != r) {
      parity ^= parity_to_parent[r];
      r = parent[r];
    }
    return r;
  };
  // Corner fans: corners of one vertex joined across shared edges; a vertex whose corners
  // form more than one fan is a non-manifold vertex (two surfaces touching at a point).
  std::vector<int> corner_parent(num_h);
  std::iota(corner_parent.begin(), corner_parent.end(), 0);
  auto corner_of = [&](int f, int v) {
    for (int c = 0; c < 3; ++c)
      if (input.faces(f, c) == v) return 3 * f + c;
    return -1;
  };

  for (int i = 0; i < num_h;) {
    int j = i;
    while (j < num_h && edges[j].key == edges[i].key) ++j;
    const int a = tail(edges[i].halfedge), b = head(edges[i].halfedge);
    if (j - i > 2) {
      throw InvalidInputException("edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") is shared by " + std::to_string(j - i) +
                                  " faces (non-manifold edge)");
    }
    if (j - i == 2) {
      const int h0 = edges[i].halfedge, h1 = edges[i + 1].halfedge;
      const int f0 = h0 / 3, f1 = h1 / 3;
      if (f0 == f1) {
        throw InvalidInputException(face_name(f0) + " uses edge (" + std::to_string(a) + ", " +
                                    std::to_string(b) + ") twice");
      }
      const int must_differ = (tail(h0) == tail(h1)) ? 1 : 0;  // same direction: flip one
      int p0, p1;
      const int r0 = root_with_parity(f0, p0), r1 = root_with_parity(f1, p1);
      if (r0 == r1) {
        if ((p0 ^ p1) != must_differ) {
          throw InvalidInputException("the surface is not orientable (the faces around " +
                                      face_name(f0) + " form a Moebius strip)");
        }
      } else {
        const int low = std::min(r0, r1), high = std::max(r0, r1);
        parent[high] = low;
        parity_to_parent[high] = p0 ^ p1 ^ must_differ;
      }
      for (int v : {a, b}) {
        const int c0 = corner_of(f0, v), c1 = corner_of(f1, v);
        unite(corner_parent, c0, c1);
      }
    }
    i = j;
  }

  MeshValidationResult result;

  // Drop isolated vertices, keeping the map to input ids.
  std::vector<int> new_index(num_v, -1);
  std::vector<char> used(num_v, 0);
  for (int f = 0; f < num_f; ++f)
    for (int c = 0; c < 3; ++c) used[input.faces(f, c)] = 1;
  for (int v = 0; v < num_v; ++v) {
    if (used[v]) {
      new_index[v] = static_cast<int>(result.original_vertex.size());
      result.original_vertex.push_back(v);
    } else {
      ++result.isolated_vertices_dropped;
    }
  }

  // Non-manifold vertices (two surfaces touching at a point): the first corner fan of a vertex
  // keeps it, every further fan gets its own copy, so each copy is a manifold vertex. This is
  // the usual repair (CGAL's duplicate_non_manifold_vertices); the copies map back to the
  // input vertex through original_vertex, and geodesics do not pass between the fans.
  std::vector<int> corner_vertex(num_h);
  std::vector<int> fan_of_vertex(num_v, -1);
  std::map<std::pair<int, int>, int> copy_of_fan;  // (input vertex, fan root) -> output vertex
  std::vector<char> split(num_v, 0);
  for (int h = 0; h < num_h; ++h) {
    const int v = tail(h);
    const int fan = find_root(corner_parent, h);
    if (fan_of_vertex[v] < 0) fan_of_vertex[v] = fan;
    if (fan_of_vertex[v] == fan) {
      corner_vertex[h] = new_index[v];
      continue;
    }
    auto [it, inserted] = copy_of_fan.emplace(std::make_pair(v, fan), 0);
    if (inserted) {
      it->second = static_cast<int>(result.original_vertex.size());
      result.original_vertex.push_back(v);
      split[v] = 1;
    }
    corner_vertex[h] = it->second;
  }
  result.non_manifold_vertices_split = static_cast<int>(std::count(split.begin(), split.end(), 1));

  // Flip faces to agree with their component's root face. Closed components are then turned
  // outward (positive signed volume); open ones keep the orientation of their first face.
  const int num_out_v = static_cast<int>(result.original_vertex.size());
  result.mesh.vertices.resize(num_out_v, 3);
  for (int v = 0; v < num_out_v; ++v)
    result.mesh.vertices.row(v) = input.vertices.row(result.original_vertex[v]);
  result.mesh.faces.resize(num_f, 3);
  std::vector<int> face_root(num_f);
  for (int f = 0; f < num_f; ++f) {
    int parity;
    face_root[f] = root_with_parity(f, parity);
    const int a = corner_vertex[3 * f], b = corner_vertex[3 * f + 1], c = corner_vertex[3 * f + 2];
    if (parity) {
      result.mesh.faces.row(f) << a, c, b;
    } else {
      result.mesh.faces.row(f) << a, b, c;
    }
  }
  std::vector<double> signed_volume(num_f, 0.0);
  std::vector<char> closed(num_f, 1);
  for (int i = 0; i < num_h;) {
    int j = i;
    while (j < num_h && edges[j].key == edges[i].key) ++j;
    if (j - i == 1) closed[face_root[edges[i].halfedge / 3]] = 0;
    i = j;
  }
  for (int f = 0; f < num_f; ++f) {
    const Eigen::Vector3d a = result.mesh.vertices.row(result.mesh.faces(f, 0));
    const Eigen::Vector3d b = result.mesh.vertices.row(result.mesh.faces(f, 1));
    const Eigen::Vector3d c = result.mesh.vertices.row(result.mesh.faces(f, 2));
    signed_volume[face_root[f]] += a.dot(b.cross(c)) / 6.0;
  }
  for (int f = 0; f < num_f; ++f) {
    const int root = face_root[f];
    if (closed[root] && signed_volume[root] < 0) {
      std::swap(result.mesh.faces(f, 1), result.mesh.faces(f, 2));
    }
    // Corner 0 never moves, so a face is reversed exactly when its corner 1 changed.
    if (result.mesh.faces(f, 1) != corner_vertex[3 * f + 1]) ++result.faces_flipped;
  }
  std::vector<char> is_root(num_f, 0);
  for (int f = 0; f < num_f; ++f) is_root[face_root[f]] = 1;
  result.num_components = static_cast<int>(std::count(is_root.begin(), is_root.end(), 1));
  return result;
}

}  // namespace rsym
