#include "kernels/halfedge_mesh.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include <Eigen/Geometry>

#include "kernels/angles.h"
#include "kernels/errors.h"
#include "kernels/union_find.h"

namespace rsym {

std::vector<KeyedHalfedge> halfedges_by_edge(const TriangleMesh& mesh) {
  const int num_v = mesh.num_vertices();
  const int num_h = 3 * mesh.num_faces();
  std::vector<KeyedHalfedge> edges(num_h);
  for (int h = 0; h < num_h; ++h) {
    const long long a = mesh.faces(h / 3, h % 3), b = mesh.faces(h / 3, (h % 3 + 1) % 3);
    edges[h] = {std::min(a, b) * num_v + std::max(a, b), h};
  }
  std::sort(edges.begin(), edges.end(), [](const KeyedHalfedge& x, const KeyedHalfedge& y) {
    return x.key < y.key || (x.key == y.key && x.halfedge < y.halfedge);
  });
  return edges;
}

HalfedgeMesh::HalfedgeMesh(const TriangleMesh& mesh) : mesh_(mesh) {
  const int num_v = num_vertices();
  const int num_h = num_halfedges();

  // Twins: directed edges sorted by their undirected key, then a->b paired with b->a.
  const std::vector<KeyedHalfedge> edges = halfedges_by_edge(mesh_);
  twin_.assign(num_h, -1);
  for (int i = 0; i < num_h;) {
    int j = i;
    while (j < num_h && edges[j].key == edges[i].key) ++j;
    const int count = j - i;
    const int a = tail(edges[i].halfedge), b = head(edges[i].halfedge);
    if (count > 2) {
      throw InvalidInputException("edge (" + std::to_string(a) + ", " + std::to_string(b) +
                                  ") is shared by " + std::to_string(count) +
                                  " faces (non-manifold edge)");
    }
    if (count == 2) {
      const int h0 = edges[i].halfedge, h1 = edges[i + 1].halfedge;
      if (tail(h0) == tail(h1)) {
        throw InvalidInputException("faces " + std::to_string(face(h0)) + " and " +
                                    std::to_string(face(h1)) +
                                    " are inconsistently oriented across edge (" +
                                    std::to_string(a) + ", " + std::to_string(b) + ")");
      }
      twin_[h0] = h1;
      twin_[h1] = h0;
    }
    i = j;
  }

  edge_length_.resize(num_h);
  corner_angle_.resize(num_h);
  for (int h = 0; h < num_h; ++h) {
    const Eigen::Vector3d p = position(tail(h));
    const Eigen::Vector3d to_head = position(head(h)) - p;
    const Eigen::Vector3d to_prev = position(tail(prev(h))) - p;
    edge_length_[h] = to_head.norm();
    // atan2 of |cross| and dot is accurate for angles near 0 and pi (acos is not).
    corner_angle_[h] = std::atan2(to_head.cross(to_prev).norm(), to_head.dot(to_prev));
  }
  // The apex of each halfedge's face in the plane of its edge, from the edge lengths alone (the
  // triangle update of kernels/local_geodesics.cpp reads it once per offer).
  apex_.resize(2 * static_cast<std::size_t>(num_h));
  for (int h = 0; h < num_h; ++h) {
    const double l12 = edge_length_[h], l13 = edge_length_[prev(h)], l23 = edge_length_[next(h)];
    const double x3 = (l12 * l12 + l13 * l13 - l23 * l23) / (2 * l12);
    apex_[2 * h] = x3;
    apex_[2 * h + 1] = std::sqrt(std::max(l13 * l13 - x3 * x3, 0.0));
  }
  mean_edge_length_ =
      num_h ? std::accumulate(edge_length_.begin(), edge_length_.end(), 0.0) / num_h : 0.0;

  // Outgoing halfedges per vertex, then each vertex's fan in counter-clockwise order.
  std::vector<int> first_outgoing(num_v, -1);
  boundary_vertex_.assign(num_v, 0);
  for (int h = 0; h < num_h; ++h) {
    const int v = tail(h);
    if (first_outgoing[v] < 0 || h < first_outgoing[v]) first_outgoing[v] = h;
    if (twin_[h] < 0) {
      boundary_vertex_[v] = 1;
      boundary_vertex_[head(h)] = 1;
    }
  }
  reference_halfedge_.assign(num_v, -1);
  for (int h = 0; h < num_h; ++h) {
    // The clockwise-most outgoing halfedge of a boundary vertex lies on the boundary.
    if (twin_[h] < 0) reference_halfedge_[tail(h)] = h;
  }
  outgoing_offset_.assign(num_v + 1, 0);
  outgoing_.clear();
  outgoing_.reserve(num_h);
  angle_scale_.assign(num_v, 1.0);
  outgoing_angle_.assign(num_h, 0.0);
  for (int v = 0; v < num_v; ++v) {
    outgoing_offset_[v] = static_cast<int>(outgoing_.size());
    if (first_outgoing[v] < 0) continue;  // no face: the validator drops such vertices
    if (reference_halfedge_[v] < 0) reference_halfedge_[v] = first_outgoing[v];
    const std::size_t fan_start = outgoing_.size();
    double angle_sum = 0;
    int h = reference_halfedge_[v];
    do {
      outgoing_angle_[h] = angle_sum;
      angle_sum += corner_angle_[h];
      outgoing_.push_back(h);
      h = rotate_ccw(h);
    } while (h >= 0 && h != reference_halfedge_[v]);
    angle_scale_[v] = is_boundary_vertex(v) ? 1.0 : kTwoPi / angle_sum;
    for (std::size_t i = fan_start; i < outgoing_.size(); ++i)
      outgoing_angle_[outgoing_[i]] *= angle_scale_[v];
  }
  outgoing_offset_[num_v] = static_cast<int>(outgoing_.size());

  std::vector<int> parent(num_v);
  std::iota(parent.begin(), parent.end(), 0);
  for (int f = 0; f < num_faces(); ++f) {
    for (int c = 1; c < 3; ++c) unite(parent, mesh_.faces(f, 0), mesh_.faces(f, c));
  }
  component_.assign(num_v, -1);
  std::vector<int> component_of_root(num_v, -1);
  num_components_ = 0;
  for (int v = 0; v < num_v; ++v) {
    const int root = find_root(parent, v);
    if (component_of_root[root] < 0) component_of_root[root] = num_components_++;
    component_[v] = component_of_root[root];
  }
}

double HalfedgeMesh::tangent_angle_of_vector(int v, const Eigen::Vector3d& w) const {
  const Eigen::Vector3d p = position(v);
  double best_angle = 0;
  double best_violation = 1e300;
  for (const int* it = outgoing_begin(v); it != outgoing_end(v); ++it) {
    const int h = *it;
    const Eigen::Vector3d e1 = (position(head(h)) - p).normalized();
    const Eigen::Vector3d e2 = (position(tail(prev(h))) - p).normalized();
    const Eigen::Vector3d n = e1.cross(e2).normalized();
    const Eigen::Vector3d projected = w - w.dot(n) * n;
    const double alpha = std::atan2(e1.cross(projected).dot(n), e1.dot(projected));
    const double corner = corner_angle_[h];
    const double violation = alpha < 0 ? -alpha : (alpha > corner ? alpha - corner : 0.0);
    if (violation < best_violation) {
      best_violation = violation;
      best_angle = outgoing_angle_[h] + angle_scale_[v] * std::clamp(alpha, 0.0, corner);
    }
  }
  return wrap_angle(best_angle);
}

Eigen::Vector3d HalfedgeMesh::vertex_normal(int v) const {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  const Eigen::Vector3d p = position(v);
  for (const int* it = outgoing_begin(v); it != outgoing_end(v); ++it) {
    const int h = *it;
    normal += (position(head(h)) - p).cross(position(tail(prev(h))) - p);  // 2 x face area
  }
  return normal.normalized();
}

void HalfedgeMesh::tangent_axes(int v, Eigen::Vector3d& e1, Eigen::Vector3d& e2) const {
  const Eigen::Vector3d n = vertex_normal(v);
  const int h = reference_halfedge_[v];
  const Eigen::Vector3d edge = position(head(h)) - position(v);
  e1 = (edge - edge.dot(n) * n).normalized();
  e2 = n.cross(e1);
}

double HalfedgeMesh::face_area(int f) const {
  const Eigen::Vector3d a = position(mesh_.faces(f, 0));
  return 0.5 * (position(mesh_.faces(f, 1)) - a).cross(position(mesh_.faces(f, 2)) - a).norm();
}

double HalfedgeMesh::total_area() const {
  double area = 0;
  for (int f = 0; f < num_faces(); ++f) area += face_area(f);
  return area;
}

}  // namespace rsym
