// farthest_point_order: each chosen point is the one farthest (along the surface) from those
// chosen before, its distance rows are geodesic distances, and points no chosen point reaches
// are never chosen.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "kernels/farthest_point_order.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"

using namespace rsym;

namespace {

HalfedgeMesh oriented(const TriangleMesh& mesh) { return HalfedgeMesh(validate_and_orient(mesh).mesh); }

// Two copies of `mesh`, the second moved by `shift` along x: two components.
TriangleMesh two_copies(const TriangleMesh& mesh, double shift) {
  TriangleMesh both;
  const int n = mesh.num_vertices(), f = mesh.num_faces();
  both.vertices.resize(2 * n, 3);
  both.faces.resize(2 * f, 3);
  both.vertices.topRows(n) = mesh.vertices;
  both.vertices.bottomRows(n) = mesh.vertices;
  both.vertices.bottomRows(n).col(0).array() += shift;
  both.faces.topRows(f) = mesh.faces;
  both.faces.bottomRows(f) = mesh.faces.array() + n;
  return both;
}

}  // namespace

TEST_CASE("farthest_point_order: greedy farthest points with geodesic distances on a plane patch") {
  const TriangleMesh patch = plane_patch(2.0, 1.0, 2000);
  const HalfedgeMesh mesh = oriented(patch);
  std::vector<int> points(static_cast<std::size_t>(mesh.num_vertices()));
  std::iota(points.begin(), points.end(), 0);
  std::rotate(points.begin(), points.begin() + mesh.num_vertices() / 2, points.end());  // start inside
  const FarthestPointOrder result = farthest_point_order(mesh, points, 6);
  REQUIRE(result.order.size() == 6);
  REQUIRE(result.distance.size() == 6);
  CHECK(result.order[0] == 0);
  for (std::size_t k = 0; k < result.order.size(); ++k) {
    REQUIRE(result.distance[k].size() == points.size());
    // The rows are distances from the chosen point: zero there, and on a plane the straight line.
    const Eigen::RowVector3d from = patch.vertices.row(points[static_cast<std::size_t>(result.order[k])]);
    CHECK(result.distance[k][static_cast<std::size_t>(result.order[k])] == 0.0);
    for (std::size_t i = 0; i < points.size(); i += 37) {
      const double straight = (patch.vertices.row(points[i]) - from).norm();
      CHECK(result.distance[k][i] >= straight - 1e-9);
      CHECK(result.distance[k][i] <= 1.05 * straight + 1e-9);
    }
    // Greedy: the k-th point is the farthest from the first k, by the rows returned.
    if (k == 0) continue;
    double best = -1;
    for (std::size_t i = 0; i < points.size(); ++i) {
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < k; ++j) nearest = std::min(nearest, result.distance[j][i]);
      best = std::max(best, nearest);
    }
    double chosen = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < k; ++j)
      chosen = std::min(chosen, result.distance[j][static_cast<std::size_t>(result.order[k])]);
    CHECK(chosen == best);
  }
  // On the [0, 2] x [0, 1] patch the first far point is a corner, the one farthest in a line.
  const Eigen::RowVector3d start = patch.vertices.row(points[0]);
  const Eigen::RowVector3d corner = patch.vertices.row(points[static_cast<std::size_t>(result.order[1])]);
  CHECK(std::min(std::abs(corner(0)), std::abs(corner(0) - 2.0)) < 0.05);
  CHECK(std::min(std::abs(corner(1)), std::abs(corner(1) - 1.0)) < 0.05);
  double farthest = 0;
  for (int v = 0; v < patch.num_vertices(); ++v) farthest = std::max(farthest, (patch.vertices.row(v) - start).norm());
  CHECK((corner - start).norm() >= 0.99 * farthest);
}

TEST_CASE("farthest_point_order: stops when every point is chosen, skips other components") {
  const HalfedgeMesh mesh = oriented(two_copies(plane_patch(1.0, 1.0, 300), 3.0));
  const int half = mesh.num_vertices() / 2;
  std::vector<int> small{0, 1, 2};
  const FarthestPointOrder all = farthest_point_order(mesh, small, 10);
  CHECK(all.order.size() == 3);  // three distinct points, then nothing farther than 0 is left
  std::vector<int> points(static_cast<std::size_t>(mesh.num_vertices()));
  std::iota(points.begin(), points.end(), 0);
  const FarthestPointOrder result = farthest_point_order(mesh, points, 8);
  REQUIRE(result.order.size() == 8);
  for (const int k : result.order) CHECK(k < half);  // the component of points[0] only
  for (std::size_t i = static_cast<std::size_t>(half); i < points.size(); i += 11)
    CHECK(std::isinf(result.distance[0][i]));
  CHECK_THROWS_AS(farthest_point_order(mesh, points, 0), std::invalid_argument);
  CHECK(farthest_point_order(mesh, {}, 3).order.empty());
}
