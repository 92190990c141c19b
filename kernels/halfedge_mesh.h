// Halfedge connectivity over a validated, consistently oriented TriangleMesh, and the
// per-vertex tangent frames in which rsym reports geodesic directions.
//
// Halfedge h = 3 f + c runs from faces(f, c) to faces(f, (c + 1) % 3) inside face f.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "kernels/triangle_mesh.h"

namespace rsym {

// Halfedge `halfedge` = 3 f + c of a mesh with the key min(a, b) * num_vertices + max(a, b)
// of its undirected edge {a, b}.
struct KeyedHalfedge {
  long long key;
  int halfedge;
};

// All 3 F halfedges of `mesh`, sorted by key and then by halfedge, so that the halfedges of
// one undirected edge stand next to each other. Any face indices in [0, num_vertices) work
// (the mesh need not be validated).
std::vector<KeyedHalfedge> halfedges_by_edge(const TriangleMesh& mesh);

class HalfedgeMesh {
 public:
  // mesh: validated and consistently oriented (see validate_and_orient in mesh_validation.h);
  // throws InvalidInputException on a non-manifold edge or inconsistent orientation.
  explicit HalfedgeMesh(const TriangleMesh& mesh);

  const TriangleMesh& mesh() const { return mesh_; }
  int num_vertices() const { return mesh_.num_vertices(); }
  int num_faces() const { return mesh_.num_faces(); }
  int num_halfedges() const { return 3 * mesh_.num_faces(); }

  static int face(int h) { return h / 3; }
  static int next(int h) { return h - h % 3 + (h % 3 + 1) % 3; }
  static int prev(int h) { return h - h % 3 + (h % 3 + 2) % 3; }
  int tail(int h) const { return mesh_.faces(h / 3, h % 3); }
  int head(int h) const { return mesh_.faces(h / 3, (h % 3 + 1) % 3); }
  // The oppositely oriented halfedge of the neighbouring face, or -1 on the boundary.
  int twin(int h) const { return twin_[h]; }

  Eigen::Vector3d position(int v) const { return mesh_.vertices.row(v).transpose(); }
  double edge_length(int h) const { return edge_length_[h]; }
  // Interior angle of face(h) at tail(h), between h and the reverse of prev(h).
  double corner_angle(int h) const { return corner_angle_[h]; }
  // The third corner of face(h), tail(prev(h)), laid out in the plane with tail(h) at the
  // origin and head(h) on the positive x axis: apex(h)[0] = x, apex(h)[1] = y >= 0.
  const double* apex(int h) const { return apex_.data() + 2 * static_cast<std::size_t>(h); }

  // The reference outgoing halfedge of v: angle 0 of v's tangent frame. For a boundary
  // vertex it is the outgoing boundary halfedge, so angles sweep the interior wedge.
  int reference_halfedge(int v) const { return reference_halfedge_[v]; }
  // Next outgoing halfedge counter-clockwise about v (outward normal), or -1 at the boundary.
  int rotate_ccw(int h) const { return twin_[prev(h)]; }
  // All outgoing halfedges of v in counter-clockwise order starting at the reference one.
  const int* outgoing_begin(int v) const { return outgoing_.data() + outgoing_offset_[v]; }
  const int* outgoing_end(int v) const { return outgoing_.data() + outgoing_offset_[v + 1]; }
  bool is_boundary_vertex(int v) const { return boundary_vertex_[v] != 0; }

  // Tangent frame of a vertex (as in geometry-central's vertex tangent spaces): the angle of
  // an outgoing halfedge is the sum of the corner angles from the reference halfedge,
  // counter-clockwise, times angle_scale(v) = 2 pi / (angle sum) at interior vertices and 1
  // on the boundary, so that the angles of an interior vertex fill exactly [0, 2 pi).
  double angle_scale(int v) const { return angle_scale_[v]; }
  double outgoing_angle(int h) const { return outgoing_angle_[h]; }

  // Angle in v's tangent frame of a 3D vector w leaving v: w is projected into the corner
  // wedge of the incident face it points into (the closest wedge if it points into none).
  double tangent_angle_of_vector(int v, const Eigen::Vector3d& w) const;
  // Area-weighted vertex normal and the 3D axes of v's frame (e1 along the reference
  // halfedge projected onto the tangent plane, e2 = normal x e1).
  Eigen::Vector3d vertex_normal(int v) const;
  void tangent_axes(int v, Eigen::Vector3d& e1, Eigen::Vector3d& e2) const;

  double face_area(int f) const;
  double total_area() const;
  double mean_edge_length() const { return mean_edge_length_; }

  // Connected components (by face adjacency through shared vertices).
  int num_components() const { return num_components_; }
  int component_of_vertex(int v) const { return component_[v]; }

 private:
  TriangleMesh mesh_;
  std::vector<int> twin_;
  std::vector<double> edge_length_;
  std::vector<double> corner_angle_;
  std::vector<double> apex_;  // 2 per halfedge
  std::vector<int> reference_halfedge_;
  std::vector<int> outgoing_offset_;
  std::vector<int> outgoing_;
  std::vector<char> boundary_vertex_;
  std::vector<double> angle_scale_;
  std::vector<double> outgoing_angle_;
  std::vector<int> component_;
  int num_components_ = 0;
  double mean_edge_length_ = 0;
};

}  // namespace rsym
