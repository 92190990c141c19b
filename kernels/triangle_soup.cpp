#include "kernels/triangle_soup.h"

#include <Eigen/Geometry>

namespace rsym {

TriangleMesh to_triangle_mesh(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<SoupTriangle>& triangles) {
  TriangleMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = points[i];
  m.faces.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f)
    for (int k = 0; k < 3; ++k) m.faces(static_cast<Eigen::Index>(f), k) = triangles[f][k];
  return m;
}

std::vector<std::vector<int>> vertex_triangles(int num_points,
                                               const std::vector<SoupTriangle>& triangles) {
  std::vector<std::vector<int>> vf(num_points);
  for (int f = 0; f < static_cast<int>(triangles.size()); ++f)
    for (int k = 0; k < 3; ++k) vf[triangles[f][k]].push_back(f);
  return vf;
}

double signed_volume(const std::vector<Eigen::Vector3d>& points,
                     const std::vector<SoupTriangle>& triangles) {
  double v = 0;
  for (const SoupTriangle& t : triangles) v += points[t[0]].dot(points[t[1]].cross(points[t[2]])) / 6.0;
  return v;
}

}  // namespace rsym
