#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "kernels/isotropic_remeshing.h"
#include "kernels/marching_tetrahedra.h"
#include "tests/support/shape_checks.h"

using namespace rsym::testing;  // the shared checks and kPi

TEST_CASE("isotropic remeshing turns a marching-tetrahedra sphere into a good mesh on the sphere",
          "[isotropic_remeshing]") {
  const double r = 1.0;
  const SphereSurface sphere(r);
  rsym::TriangleSoup soup =
      rsym::marching_tetrahedra(sphere, Eigen::Vector3d(-1.3, -1.27, -1.31), Eigen::Vector3d::Constant(1.3), 0.08);
  const int input_vertices = static_cast<int>(soup.points.size());
  rsym::IsotropicRemesher remesher(sphere, std::move(soup.points), std::move(soup.triangles));
  remesher.project_all();
  CHECK(std::abs(remesher.area() / (4 * kPi * r * r) - 1) < 0.01);
  const int target = 3000;
  double L = std::sqrt(remesher.area() / (0.8660254 * target));
  for (int round = 0; round < 3; ++round) {
    remesher.iterate(L, 4);
    L *= std::sqrt(static_cast<double>(remesher.alive_vertices()) / target);
  }
  const Eigen::Vector3d pole(0, 0, r);
  const int locked = remesher.nearest_vertex(pole);
  REQUIRE(locked >= 0);
  remesher.lock_at(locked, pole);
  remesher.finish(4);
  std::vector<int> remap;
  const rsym::TriangleMesh mesh = remesher.compact(remap);
  REQUIRE(remap.size() >= static_cast<size_t>(input_vertices));
  REQUIRE(remap[locked] >= 0);
  CHECK(mesh.vertices.row(remap[locked]).transpose() == pole);  // never moved again
  CHECK(remesher.alive_vertices() == mesh.num_vertices());
  double worst = 0;
  for (int v = 0; v < mesh.num_vertices(); ++v) worst = std::max(worst, std::abs(mesh.vertices.row(v).norm() - r));
  CHECK(worst < 1e-9);
  check_quality("remeshed sphere", mesh, Expect{true, 2, 4 * kPi * r * r, target}, target);
}
