#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "kernels/marching_tetrahedra.h"
#include "kernels/triangle_soup.h"
#include "tests/support/shape_checks.h"

using namespace rsym::testing;  // the shared checks and kPi

namespace {

void check_closed_sphere_topology(const MeshStats& s) {
  CHECK(s.manifold_edges);
  CHECK(s.consistent_orientation);
  CHECK(s.boundary_edges == 0);
  CHECK(s.euler == 2);
  CHECK(s.signed_volume > 0);  // counter-clockwise seen from outside
  CHECK_FALSE(s.unused_vertices);
  CHECK_FALSE(s.duplicate_vertices);
}

}  // namespace

TEST_CASE("marching tetrahedra mesh a sphere as a closed outward surface", "[marching_tetrahedra]") {
  const double r = 1.0, h = 0.05;
  const SphereSurface sphere(r);
  // An origin off the grid's symmetric position, so no grid point lies on the surface.
  const rsym::TriangleSoup soup =
      rsym::marching_tetrahedra(sphere, Eigen::Vector3d(-1.3, -1.27, -1.31), Eigen::Vector3d::Constant(1.3), h);
  REQUIRE(soup.points.size() > 1000);
  const MeshStats s = stats(rsym::to_triangle_mesh(soup.points, soup.triangles));
  INFO("V=" << s.V << " F=" << s.F << " area=" << s.area << " euler=" << s.euler);
  check_closed_sphere_topology(s);
  CHECK(std::abs(s.area / (4 * kPi * r * r) - 1) < 0.01);
  CHECK(std::abs(s.signed_volume / (4.0 / 3.0 * kPi * r * r * r) - 1) < 0.01);
  // Every point lies on a grid edge that the sphere crosses, near the crossing.
  double worst = 0;
  for (const Eigen::Vector3d& p : soup.points) worst = std::max(worst, std::abs(p.norm() - r));
  CHECK(worst < 0.1 * h);
  // Triangles only join points of one cube: no edge is longer than a cube diagonal.
  double longest = 0;
  for (const rsym::SoupTriangle& t : soup.triangles)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, (soup.points[t[k]] - soup.points[t[(k + 1) % 3]]).norm());
  CHECK(longest < std::sqrt(3.0) * h);
}

TEST_CASE("marching tetrahedra close a surface that leaves the grid", "[marching_tetrahedra]") {
  const SphereSurface sphere(1.0);
  // The grid holds the sphere's cap z > 0.5 only; the outer layer closes it with a lid.
  const rsym::TriangleSoup soup = rsym::marching_tetrahedra(
      sphere, Eigen::Vector3d(-1.2, -1.2, 0.5), Eigen::Vector3d(1.2, 1.2, 1.2), 0.05);
  const MeshStats s = stats(rsym::to_triangle_mesh(soup.points, soup.triangles));
  check_closed_sphere_topology(s);
  double lowest = 1e300;
  for (const Eigen::Vector3d& p : soup.points) lowest = std::min(lowest, p.z());
  CHECK(lowest > 0.5);
}

TEST_CASE("marching tetrahedra of a field with no sign change is empty", "[marching_tetrahedra]") {
  const SphereSurface sphere(1.0);
  const rsym::TriangleSoup soup = rsym::marching_tetrahedra(
      sphere, Eigen::Vector3d::Constant(2.0), Eigen::Vector3d::Constant(3.0), 0.1);
  CHECK(soup.points.empty());
  CHECK(soup.triangles.empty());
}
