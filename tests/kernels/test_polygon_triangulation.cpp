// Ear-clipping triangulation of one polygon (kernels/polygon_triangulation.h): known
// triangles for convex, non-convex and degenerate polygons, and the invariants every
// triangulation of a simple planar polygon must have (n - 2 triangles of its corners, each
// inside the polygon with the polygon's orientation, total area preserved), also for a
// polygon tilted in 3D and far from the origin.
#include <Eigen/Geometry>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "kernels/polygon_triangulation.h"

using namespace rsym;

namespace {

using Triangle = std::array<int, 3>;
using Points2 = std::vector<Eigen::Vector2d>;

// The polygon's corners (x, y) as vertices 0..n-1 in the plane z = 0, rotated and moved.
VertexMatrix place(const Points2& flat,
                   const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(),
                   const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  VertexMatrix vertices(static_cast<Eigen::Index>(flat.size()), 3);
  for (size_t i = 0; i < flat.size(); ++i) {
    vertices.row(i) =
        (rotation * Eigen::Vector3d(flat[i].x(), flat[i].y(), 0) + offset).transpose();
  }
  return vertices;
}

std::vector<int> identity_corners(int n) {
  std::vector<int> corners(n);
  for (int i = 0; i < n; ++i) corners[i] = i;
  return corners;
}

std::vector<Triangle> triangulate(const VertexMatrix& vertices, const std::vector<int>& corners) {
  PolygonTriangulator triangulator;
  std::vector<int> ids;
  triangulator.triangulate(vertices, corners.data(), static_cast<int>(corners.size()), ids);
  REQUIRE(ids.size() % 3 == 0);
  std::vector<Triangle> triangles;
  for (size_t t = 0; t < ids.size(); t += 3) triangles.push_back({ids[t], ids[t + 1], ids[t + 2]});
  return triangles;
}

// Shoelace area, positive for a counter-clockwise polygon.
double signed_area(const Points2& polygon) {
  double twice = 0;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return twice / 2;
}

// Even-odd crossing test; only used for points well away from the boundary.
bool inside(const Points2& polygon, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      in = !in;
  }
  return in;
}

// The invariants of a triangulation of a simple polygon: `flat` holds vertex i's position in
// the polygon's own plane, `vertices` its position in 3D, `normal` the side the polygon's
// winding faces in 3D.
void check_triangulation(const Points2& flat, const VertexMatrix& vertices,
                         const Eigen::Vector3d& normal, const std::vector<Triangle>& triangles) {
  const int n = static_cast<int>(flat.size());
  REQUIRE(static_cast<int>(triangles.size()) == n - 2);
  double area = 0;
  for (const Triangle& t : triangles) {
    INFO("triangle " << t[0] << " " << t[1] << " " << t[2]);
    for (int id : t) REQUIRE((id >= 0 && id < n));
    const Eigen::Vector3d a = vertices.row(t[0]), b = vertices.row(t[1]), c = vertices.row(t[2]);
    const Eigen::Vector3d doubled_area_vector = (b - a).cross(c - a);
    CHECK(doubled_area_vector.dot(normal) > 1e-9);  // a real triangle, oriented as the polygon
    area += 0.5 * doubled_area_vector.norm();
    CHECK(inside(flat, (flat[t[0]] + flat[t[1]] + flat[t[2]]) / 3));
  }
  CHECK(area == Approx(std::abs(signed_area(flat))).epsilon(1e-12));
}

// The same for a polygon in the plane z = 0, counter-clockwise.
void check_triangulation(const Points2& flat, const std::vector<Triangle>& triangles) {
  check_triangulation(flat, place(flat), Eigen::Vector3d::UnitZ(), triangles);
}

// An L of area 3 starting at (2, 1), so that corner 1 is the reflex corner (1, 1): the first
// corner ear clipping tries is not an ear, and a fan from corner 0 would put a triangle
// outside the L.
const Points2 kLShape = {{2, 1}, {1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}};
const std::vector<Triangle> kLShapeTriangles = {{1, 2, 3}, {1, 3, 4}, {1, 4, 5}, {1, 5, 0}};

}  // namespace

TEST_CASE("polygon_triangulation: a triangle is returned as it is",
          "[kernels][polygon_triangulation]") {
  const VertexMatrix vertices = place({{0, 0}, {1, 0}, {0, 1}, {5, 5}});
  CHECK(triangulate(vertices, {3, 0, 1}) == std::vector<Triangle>{{3, 0, 1}});
}

TEST_CASE("polygon_triangulation: a convex polygon becomes the fan from its first corner",
          "[kernels][polygon_triangulation]") {
  // A regular pentagon whose corners are stored out of order: the triangles name vertex ids.
  Points2 pentagon;
  for (int k = 0; k < 5; ++k) {
    const double angle = 2 * M_PI * k / 5;
    pentagon.push_back({std::cos(angle), std::sin(angle)});
  }
  const std::vector<int> order = {3, 0, 4, 1, 2};  // vertex order[k] holds corner k
  Points2 stored(5);
  for (int k = 0; k < 5; ++k) stored[order[k]] = pentagon[k];
  const std::vector<Triangle> triangles = triangulate(place(stored), order);
  CHECK(triangles == std::vector<Triangle>{{3, 0, 4}, {3, 4, 1}, {3, 1, 2}});

  SECTION("a convex quad is split along the diagonal from corner 0") {
    const Points2 quad = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const auto quad_triangles = triangulate(place(quad), identity_corners(4));
    CHECK(quad_triangles == std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}});
    check_triangulation(quad, quad_triangles);
  }
  SECTION("triangles are appended after what the output already holds") {
    PolygonTriangulator triangulator;
    std::vector<int> ids = {7, 8, 9};
    const std::vector<int> corners = identity_corners(4);
    triangulator.triangulate(place({{0, 0}, {1, 0}, {1, 1}, {0, 1}}), corners.data(), 4, ids);
    CHECK(ids == std::vector<int>{7, 8, 9, 0, 1, 2, 0, 2, 3});
  }
}

TEST_CASE("polygon_triangulation: a dart skips the ear that holds its reflex corner",
          "[kernels][polygon_triangulation]") {
  // Corner 1's triangle (0 1 2) is convex but contains the reflex corner 3 (2, 1).
  const Points2 dart = {{0, 0}, {4, 0}, {2, 4}, {2, 1}};
  const auto triangles = triangulate(place(dart), identity_corners(4));
  CHECK(triangles == std::vector<Triangle>{{1, 2, 3}, {1, 3, 0}});
  check_triangulation(dart, triangles);
}

TEST_CASE("polygon_triangulation: an L skips its reflex corner",
          "[kernels][polygon_triangulation]") {
  const auto triangles = triangulate(place(kLShape), identity_corners(6));
  CHECK(triangles == kLShapeTriangles);
  check_triangulation(kLShape, triangles);
}

TEST_CASE("polygon_triangulation: a star's triangles stay inside it",
          "[kernels][polygon_triangulation]") {
  // Five points (radius 2) and five reflex inner corners (radius 0.8), from a point.
  Points2 star;
  for (int k = 0; k < 10; ++k) {
    const double angle = M_PI / 2 + M_PI * k / 5;
    const double radius = k % 2 == 0 ? 2.0 : 0.8;
    star.push_back({radius * std::cos(angle), radius * std::sin(angle)});
  }
  check_triangulation(star, triangulate(place(star), identity_corners(10)));
}

TEST_CASE("polygon_triangulation: a planar polygon tilted in 3D far from the origin",
          "[kernels][polygon_triangulation]") {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(-3, 1, 2).normalized()).toRotationMatrix();
  const Eigen::Vector3d offset(1000, -2500, 700);
  const VertexMatrix vertices = place(kLShape, rotation, offset);

  const Eigen::Vector3d normal = rotation * Eigen::Vector3d::UnitZ();
  SECTION("same triangles as in its own plane") {
    const auto triangles = triangulate(vertices, identity_corners(6));
    CHECK(triangles == kLShapeTriangles);
    check_triangulation(kLShape, vertices, normal, triangles);
  }
  SECTION("the reversed polygon gets triangles facing the other way") {
    const auto triangles = triangulate(vertices, {5, 4, 3, 2, 1, 0});
    check_triangulation(kLShape, vertices, -normal, triangles);
  }
}

TEST_CASE("polygon_triangulation: degenerate polygons are fanned",
          "[kernels][polygon_triangulation]") {
  SECTION("collinear corners") {
    const VertexMatrix vertices = place({{0, 0}, {1, 0}, {3, 0}, {2, 0}, {-1, 0}});
    CHECK(triangulate(vertices, identity_corners(5)) ==
          std::vector<Triangle>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}});
  }
  SECTION("coincident corners") {
    const VertexMatrix vertices = place({{1, 1}, {1, 1}, {1, 1}, {1, 1}});
    CHECK(triangulate(vertices, {2, 0, 3, 1}) == std::vector<Triangle>{{2, 0, 3}, {2, 3, 1}});
  }
  SECTION("a self-intersecting pentagram still gives n - 2 triangles of its corners") {
    Points2 pentagram;
    for (int k = 0; k < 5; ++k) {
      const double angle = M_PI / 2 + 4 * M_PI * k / 5;
      pentagram.push_back({std::cos(angle), std::sin(angle)});
    }
    const auto triangles = triangulate(place(pentagram), identity_corners(5));
    REQUIRE(triangles.size() == 3);
    for (const Triangle& t : triangles) {
      for (int id : t) CHECK((id >= 0 && id < 5));
      CHECK(t[0] != t[1]);
      CHECK(t[1] != t[2]);
      CHECK(t[0] != t[2]);
    }
  }
}
