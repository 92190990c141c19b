// Checks shared by the tests of the shape generators (kernels/primitive_shapes.h,
// kernels/arms_body.h, kernels/builtin_shapes.h, kernels/marching_tetrahedra.h,
// kernels/isotropic_remeshing.h): mesh statistics, the quality every generated mesh must
// have, and a sphere as an implicit surface.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "kernels/angles.h"
#include "kernels/implicit_surface.h"
#include "kernels/primitive_shapes.h"
#include "kernels/triangle_mesh.h"

namespace rsym::testing {

using rsym::kPi;

struct MeshStats {
  int V = 0, E = 0, F = 0;
  int boundary_edges = 0;
  bool manifold_edges = true;        // every undirected edge in 1 or 2 faces
  bool consistent_orientation = true;  // every directed edge at most once
  int euler = 0;
  double min_area = 0, area = 0, signed_volume = 0;
  double min_angle_deg = 180, frac_under_25 = 0;
  double edge_ratio = 0, mean_edge = 0;
  bool unused_vertices = false;
  bool duplicate_vertices = false;
};

inline MeshStats stats(const rsym::TriangleMesh& m) {
  MeshStats s;
  s.V = m.num_vertices();
  s.F = m.num_faces();
  std::map<std::pair<int, int>, int> undirected;
  std::set<std::pair<int, int>> directed;
  std::vector<char> used(s.V, 0);
  double emin = 1e300, emax = 0, esum = 0;
  int under25 = 0;
  s.min_area = 1e300;
  for (int f = 0; f < s.F; ++f) {
    Eigen::Vector3d p[3];
    for (int k = 0; k < 3; ++k) {
      const int a = m.faces(f, k), b = m.faces(f, (k + 1) % 3);
      used[a] = 1;
      if (!directed.insert({a, b}).second) s.consistent_orientation = false;
      undirected[{std::min(a, b), std::max(a, b)}]++;
      p[k] = m.vertices.row(a).transpose();
    }
    const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
    const double area = 0.5 * n.norm();
    s.area += area;
    s.min_area = std::min(s.min_area, area);
    s.signed_volume += p[0].dot(p[1].cross(p[2])) / 6.0;
    double fmin = 180;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d u = p[(k + 1) % 3] - p[k], v = p[(k + 2) % 3] - p[k];
      const double ang = std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / kPi;
      fmin = std::min(fmin, ang);
    }
    s.min_angle_deg = std::min(s.min_angle_deg, fmin);
    if (fmin < 25.0) ++under25;
  }
  for (const auto& e : undirected) {
    if (e.second > 2) s.manifold_edges = false;
    if (e.second == 1) ++s.boundary_edges;
    const double len = (m.vertices.row(e.first.first) - m.vertices.row(e.first.second)).norm();
    emin = std::min(emin, len);
    emax = std::max(emax, len);
    esum += len;
  }
  s.E = static_cast<int>(undirected.size());
  s.euler = s.V - s.E + s.F;
  s.frac_under_25 = static_cast<double>(under25) / std::max(1, s.F);
  s.edge_ratio = emax / emin;
  s.mean_edge = esum / std::max(1, s.E);
  s.unused_vertices = std::count(used.begin(), used.end(), 0) > 0;
  // duplicate positions: neighbours after sorting
  std::vector<std::array<double, 3>> pos(s.V);
  for (int v = 0; v < s.V; ++v) pos[v] = {m.vertices(v, 0), m.vertices(v, 1), m.vertices(v, 2)};
  std::sort(pos.begin(), pos.end());
  for (int v = 1; v < s.V; ++v) {
    const double d = std::sqrt(std::pow(pos[v][0] - pos[v - 1][0], 2) + std::pow(pos[v][1] - pos[v - 1][1], 2) +
                               std::pow(pos[v][2] - pos[v - 1][2], 2));
    if (d < 1e-9 * s.mean_edge) s.duplicate_vertices = true;
  }
  return s;
}

inline double ellipsoid_area(double a, double b, double c) {
  const int nt = 1000, np = 2000;
  double A = 0;
  for (int i = 0; i < nt; ++i) {
    const double t = (i + 0.5) * kPi / nt;
    for (int j = 0; j < np; ++j) {
      const double p = (j + 0.5) * 2 * kPi / np;
      const Eigen::Vector3d rt(a * std::cos(t) * std::cos(p), b * std::cos(t) * std::sin(p), -c * std::sin(t));
      const Eigen::Vector3d rp(-a * std::sin(t) * std::sin(p), b * std::sin(t) * std::cos(p), 0);
      A += rt.cross(rp).norm();
    }
  }
  return A * (kPi / nt) * (2 * kPi / np);
}

struct Expect {
  bool closed;
  int euler;
  double area;  // <= 0: no analytic value
  int default_target;
  double max_edge_ratio = 3.0;  // longest over shortest edge
};

// Topology, area and default vertex target of every builtin shape (kernels/builtin_shapes.h).
inline std::map<std::string, Expect> builtin_expectations() {
  return {
      {"sphere", {true, 2, 4 * kPi, 5000}},
      {"plane", {false, 1, 2.0, 5000}},
      {"cylinder", {false, 0, 2 * kPi * 0.5 * 2.0, 5000}},
      {"torus", {true, 0, 4 * kPi * kPi * 1.0 * 0.35, 6000}},
      {"ellipsoid-revolution", {true, 2, ellipsoid_area(1.0, 1.0, 0.6), 5000}},
      {"ellipsoid-triaxial", {true, 2, ellipsoid_area(1.2, 0.9, 0.6), 5000}},
      {"cube", {true, 2, 6.0, 5000}},
      {"wavy-sheet", {false, 1, 1.0 * rsym::wavy_sheet_arclength(2.0, 0.1, 1.0), 5000}},
      {"bumpy-sphere", {true, 2, -1, 12000}},
      {"arms", {true, 2, -1, 6000}},
      {"arms-bent", {true, 2, -1, 6000}},
      {"arms-dihedral", {true, 2, -1, 12000}},
      // Its flat faces differ in size (random radii and turns) and are split at one frequency.
      {"polyhedron-dihedral", {true, 2, -1, 12000, 4.5}},
      {"tripod", {true, 2, -1, 6000}},
      {"tripod-distinct", {true, 2, -1, 6000}},
  };
}

inline void check_quality(const std::string& name, const rsym::TriangleMesh& m, const Expect& e,
                   int target) {
  const MeshStats s = stats(m);
  INFO(name << ": V=" << s.V << " F=" << s.F << " min angle=" << s.min_angle_deg
            << " under25=" << s.frac_under_25 << " edge ratio=" << s.edge_ratio
            << " area=" << s.area << " (expected " << e.area << ") euler=" << s.euler
            << " boundary edges=" << s.boundary_edges);
  WARN(name << ": V=" << s.V << " min angle=" << s.min_angle_deg << " under25=" << s.frac_under_25
            << " edge ratio=" << s.edge_ratio << " area err="
            << (e.area > 0 ? s.area / e.area - 1 : 0.0));
  CHECK(s.manifold_edges);
  CHECK(s.consistent_orientation);
  CHECK_FALSE(s.unused_vertices);
  CHECK_FALSE(s.duplicate_vertices);
  if (e.closed) {
    CHECK(s.boundary_edges == 0);
    CHECK(s.signed_volume > 0);
  } else {
    CHECK(s.boundary_edges > 0);
  }
  CHECK(s.euler == e.euler);
  CHECK(s.min_area > 1e-6 * s.mean_edge * s.mean_edge);
  CHECK(s.min_angle_deg > 15.0);
  CHECK(s.frac_under_25 < 0.05);
  CHECK(s.edge_ratio < e.max_edge_ratio);
  CHECK(std::abs(s.V - target) < 0.3 * target);
  if (e.area > 0) CHECK(std::abs(s.area / e.area - 1.0) < 0.01);
}

// Area of faces near p, with a smooth Gaussian weight (insensitive to the mesh's details).
inline double weighted_area(const rsym::TriangleMesh& m, const Eigen::Vector3d& p, double sigma) {
  double A = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d a = m.vertices.row(m.faces(f, 0)), b = m.vertices.row(m.faces(f, 1)),
                          c = m.vertices.row(m.faces(f, 2));
    const double d2 = ((a + b + c) / 3.0 - p).squaredNorm();
    A += 0.5 * (b - a).cross(c - a).norm() * std::exp(-d2 / (2 * sigma * sigma));
  }
  return A;
}

// The 9 non-identity elements of the dihedral group D5 about the z axis, as the D5 builtins
// (builtin:polyhedron-dihedral, builtin:arms-dihedral) hold them: the rotations by 2 pi k / 5
// (k = 1..4) and the mirrors through the vertical planes at azimuths pi k / 5 (k = 0..4).
inline std::vector<Eigen::Matrix3d> dihedral_elements() {
  std::vector<Eigen::Matrix3d> out;
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * kPi * k / 5, c = std::cos(a), s = std::sin(a);
    Eigen::Matrix3d rotation, mirror;
    rotation << c, -s, 0, s, c, 0, 0, 0, 1;
    mirror << c, s, 0, s, -c, 0, 0, 0, 1;
    if (k > 0) out.push_back(rotation);
    out.push_back(mirror);
  }
  return out;
}

// The sphere |p| = radius as a signed distance (negative inside).
struct SphereSurface : ImplicitSurface {
  double radius = 1.0;
  explicit SphereSurface(double r) : radius(r) {}
  double value(const Eigen::Vector3d& p) const override { return p.norm() - radius; }
};

}  // namespace rsym::testing
