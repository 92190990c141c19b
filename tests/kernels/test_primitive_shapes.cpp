#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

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
