#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/Core>

#include "kernels/implicit_surface.h"
#include "tests/support/shape_checks.h"

using rsym::testing::SphereSurface;

TEST_CASE("implicit surface gradient and projection on a sphere", "[implicit_surface]") {
  const SphereSurface sphere(2.0);
  const Eigen::Vector3d p(1.0, 2.0, 2.0);  // |p| = 3
  CHECK((sphere.gradient(p) - p / 3.0).norm() < 1e-8);
  Eigen::Vector3d q(3.0, 0.0, 4.0);  // |q| = 5, projects to 2 q / 5
  const Eigen::Vector3d n = sphere.project(q);
  // Newton moves along the finite-difference gradient: on the surface to rounding, along
  // it only to the gradient's accuracy.
  CHECK(std::abs(q.norm() - 2.0) < 1e-12);
  CHECK((q - Eigen::Vector3d(1.2, 0.0, 1.6)).norm() < 1e-8);
  CHECK((n - Eigen::Vector3d(0.6, 0.0, 0.8)).norm() < 1e-8);
  CHECK(std::abs(n.norm() - 1) < 1e-15);
  Eigen::Vector3d inside(0.1, -0.2, 0.3);
  sphere.project(inside);
  CHECK(std::abs(inside.norm() - 2.0) < 1e-12);
}
