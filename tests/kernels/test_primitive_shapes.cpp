#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "kernels/primitive_shapes.h"
#include "tests/support/shape_checks.h"

using namespace rsym::testing;  // the shared checks and kPi

TEST_CASE("primitive generators are deterministic", "[primitive_shapes][shape_generators]") {
  const auto a = rsym::bumpy_sphere(1.0, 12, 0.15, 7, 3000);
  const auto b = rsym::bumpy_sphere(1.0, 12, 0.15, 7, 3000);
  const auto c = rsym::bumpy_sphere(1.0, 12, 0.15, 8, 3000);
  CHECK(a.vertices == b.vertices);
  CHECK(a.faces == b.faces);
  CHECK_FALSE(a.vertices == c.vertices);
  const auto e1 = rsym::ellipsoid(1.2, 0.9, 0.6, 2000);
  const auto e2 = rsym::ellipsoid(1.2, 0.9, 0.6, 2000);
  CHECK(e1.vertices == e2.vertices);
}

TEST_CASE("sphere and ellipsoid vertices lie on their surfaces", "[primitive_shapes][shape_generators]") {
  const auto s = rsym::icosphere(2.0, 3000);
  for (int v = 0; v < s.num_vertices(); ++v) CHECK(std::abs(s.vertices.row(v).norm() - 2.0) < 1e-12);
  const auto e = rsym::ellipsoid(1.2, 0.9, 0.6, 3000);
  double worst = 0;
  for (int v = 0; v < e.num_vertices(); ++v) {
    const double f = std::pow(e.vertices(v, 0) / 1.2, 2) + std::pow(e.vertices(v, 1) / 0.9, 2) +
                     std::pow(e.vertices(v, 2) / 0.6, 2) - 1;
    worst = std::max(worst, std::abs(f));
  }
  CHECK(worst < 1e-10);
}

TEST_CASE("wavy sheet is isometric to its flat domain", "[primitive_shapes][shape_generators]") {
  const auto w = rsym::wavy_sheet(2.0, 1.0, 0.1, 1.0, 5000);
  const auto f = rsym::wavy_sheet_flat_domain(2.0, 1.0, 0.1, 1.0, 5000);
  REQUIRE(w.faces == f.faces);
  REQUIRE(w.num_vertices() == f.num_vertices());
  const MeshStats sw = stats(w), sf = stats(f);
  CHECK(std::abs(sw.area / sf.area - 1) < 1e-3);
  CHECK(std::abs(sf.area - rsym::wavy_sheet_arclength(2.0, 0.1, 1.0)) < 1e-9);
  CHECK(sf.min_angle_deg > 25.0);
  for (int v = 0; v < f.num_vertices(); ++v) CHECK(f.vertices(v, 2) == 0.0);
  double worst = 0;
  for (int t = 0; t < w.num_faces(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = w.faces(t, k), b = w.faces(t, (k + 1) % 3);
      const double lw = (w.vertices.row(a) - w.vertices.row(b)).norm();
      const double lf = (f.vertices.row(a) - f.vertices.row(b)).norm();
      worst = std::max(worst, std::abs(lw / lf - 1));
    }
  CHECK(worst < 2e-3);  // chord vs arc only
  // the sheet follows z = a sin(2 pi x / lambda)
  for (int v = 0; v < w.num_vertices(); ++v)
    CHECK(std::abs(w.vertices(v, 2) - 0.1 * std::sin(2 * kPi * w.vertices(v, 0))) < 1e-12);
}

TEST_CASE("the dihedral polyhedron is symmetric under D5 and flat away from its corners",
          "[primitive_shapes][shape_generators]") {
  const rsym::TriangleMesh m = rsym::dihedral_polyhedron(7, 0.2, 1, 12000);
  const int n = m.num_vertices();
  REQUIRE(n > 10000);
  // Every element of D5 carries the vertex set onto itself (the finer icosphere and its map
  // onto the faces are both equivariant), up to round-off.
  double mean_edge = 0;
  for (int f = 0; f < m.num_faces(); ++f)
    mean_edge += (m.vertices.row(m.faces(f, 0)) - m.vertices.row(m.faces(f, 1))).norm();
  mean_edge /= m.num_faces();
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int v = 0; v < n; ++v) order[static_cast<std::size_t>(v)] = v;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return m.vertices(a, 2) < m.vertices(b, 2); });
  auto nearest = [&](const Eigen::Vector3d& q) {  // among the vertices at q's height
    double best = INFINITY;
    auto first = std::lower_bound(order.begin(), order.end(), q.z() - 1e-6,
                                  [&](int v, double z) { return m.vertices(v, 2) < z; });
    for (auto it = first; it != order.end() && m.vertices(*it, 2) <= q.z() + 1e-6; ++it)
      best = std::min(best, (m.vertices.row(*it).transpose() - q).norm());
    return best;
  };
  double worst = 0;
  for (const Eigen::Matrix3d& g : dihedral_elements())
    for (int v = 0; v < n; v += 7) worst = std::max(worst, nearest(g * m.vertices.row(v).transpose()));
  INFO("worst distance of an image vertex to the mesh's vertices: " << worst / mean_edge << " edges");
  CHECK(worst < 1e-6 * mean_edge);
  // Intrinsically flat except at the coarse corners: the angle sum is 2 pi at all but a few
  // hundred vertices (492 corners for frequency 7), and the corners' deficits are not all equal.
  int cones = 0;
  std::vector<double> angle_sum(static_cast<std::size_t>(n), 0.0);
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d p = m.vertices.row(m.faces(f, i)), q = m.vertices.row(m.faces(f, (i + 1) % 3)),
                            r = m.vertices.row(m.faces(f, (i + 2) % 3));
      angle_sum[static_cast<std::size_t>(m.faces(f, i))] += std::acos(std::clamp((q - p).normalized().dot((r - p).normalized()), -1.0, 1.0));
    }
  double smallest = INFINITY, largest = 0;
  for (double sum : angle_sum) {
    const double deficit = 2 * kPi - sum;
    if (std::abs(deficit) < 1e-6) continue;
    ++cones;
    smallest = std::min(smallest, deficit);
    largest = std::max(largest, deficit);
  }
  CHECK(cones == 492);
  CHECK(largest - smallest > 0.01);
}
