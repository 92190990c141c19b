#include <catch2/catch.hpp>

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kernels/triangle_soup.h"

namespace {

// The unit corner tetrahedron, counter-clockwise seen from outside.
const std::vector<Eigen::Vector3d> kPoints = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
const std::vector<rsym::SoupTriangle> kTriangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};

}  // namespace

TEST_CASE("triangle soup becomes a mesh in the same order", "[triangle_soup]") {
  const rsym::TriangleMesh m = rsym::to_triangle_mesh(kPoints, kTriangles);
  REQUIRE(m.num_vertices() == 4);
  REQUIRE(m.num_faces() == 4);
  for (int v = 0; v < 4; ++v) CHECK(m.vertices.row(v).transpose() == kPoints[v]);
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 3; ++k) CHECK(m.faces(f, k) == kTriangles[f][k]);
}

TEST_CASE("triangle soup incidence and signed volume", "[triangle_soup]") {
  const auto vf = rsym::vertex_triangles(5, kTriangles);
  REQUIRE(vf.size() == 5);
  CHECK(vf[0] == std::vector<int>{0, 1, 2});
  CHECK(vf[1] == std::vector<int>{0, 1, 3});
  CHECK(vf[3] == std::vector<int>{1, 2, 3});
  CHECK(vf[4].empty());
  CHECK(rsym::signed_volume(kPoints, kTriangles) == Approx(1.0 / 6.0).epsilon(1e-15));
  std::vector<rsym::SoupTriangle> flipped = kTriangles;
  for (auto& t : flipped) std::swap(t[1], t[2]);
  CHECK(rsym::signed_volume(kPoints, flipped) == Approx(-1.0 / 6.0).epsilon(1e-15));
}
