// Triangle lists under construction: points and index triples, before they become a
// TriangleMesh. The generators (primitive_shapes, marching_tetrahedra, isotropic_remeshing)
// build and edit meshes in this form.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "kernels/triangle_mesh.h"

namespace rsym {

using SoupTriangle = std::array<int, 3>;

// points: N positions; triangles: T index triples into points.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> points;
  std::vector<SoupTriangle> triangles;
};

// The same points and triangles, in the same order, as a TriangleMesh (N x 3, T x 3).
TriangleMesh to_triangle_mesh(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<SoupTriangle>& triangles);

// For each of the num_points points, the indices of the triangles that use it, ascending.
std::vector<std::vector<int>> vertex_triangles(int num_points,
                                               const std::vector<SoupTriangle>& triangles);

// Signed volume enclosed by the triangles (divergence theorem, sum of p0 . (p1 x p2) / 6):
// positive for a closed surface oriented counter-clockwise seen from outside.
double signed_volume(const std::vector<Eigen::Vector3d>& points,
                     const std::vector<SoupTriangle>& triangles);

}  // namespace rsym
