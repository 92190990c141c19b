// The mesh renderer: camera directions, fitting, the depth order of surfaces, headlight
// shading values and the visibility test used for markers.
#include <catch2/catch.hpp>

#include <cmath>

#include "io/mesh_renderer.h"
#include "kernels/errors.h"
#include "tests/support/image_checks.h"

using namespace rsym;
using rsym::testing::count_pixels;

namespace {

const Rgb kRed{255, 0, 0}, kBlue{0, 0, 255}, kWhite{255, 255, 255};

// A unit square [0, 1]^2 at height z (two triangles), optionally a second one at height z2.
TriangleMesh squares(const std::vector<double>& heights) {
  TriangleMesh mesh;
  mesh.vertices.resize(4 * heights.size(), 3);
  mesh.faces.resize(2 * heights.size(), 3);
  for (std::size_t k = 0; k < heights.size(); ++k) {
    const int b = static_cast<int>(4 * k);
    mesh.vertices.row(b + 0) << 0, 0, heights[k];
    mesh.vertices.row(b + 1) << 1, 0, heights[k];
    mesh.vertices.row(b + 2) << 1, 1, heights[k];
    mesh.vertices.row(b + 3) << 0, 1, heights[k];
    mesh.faces.row(2 * k) << b, b + 1, b + 2;
    mesh.faces.row(2 * k + 1) << b, b + 2, b + 3;
  }
  return mesh;
}

MeshViewOptions top_view() {
  MeshViewOptions options;
  options.width = options.height = 100;
  options.elevation_degrees = 90;  // from +z, straight down
  return options;
}

}  // namespace

TEST_CASE("a square seen face-on fills the picture minus the margin, fully lit", "[io][render]") {
  const TriangleMesh mesh = squares({0.0});
  const MeshRendering r = render_mesh(mesh, std::vector<Rgb>(4, kRed), top_view());
  REQUIRE(r.image.width() == 100);
  // Face-on: shade 1, the exact colour; the 4% margin (4 px per side) stays background.
  CHECK(r.image.pixel(50, 50) == kRed);
  CHECK(r.image.pixel(1, 1) == kWhite);
  CHECK(r.image.pixel(98, 50) == kWhite);
  const int red = count_pixels(r.image, kRed);
  CHECK(red >= 90 * 90);   // interior 92 x 92, edge pixels blended
  CHECK(red <= 92 * 92);
  const Eigen::Vector3d centre = r.projection.project(Eigen::Vector3d(0.5, 0.5, 0));
  CHECK(centre.x() == Approx(50));
  CHECK(centre.y() == Approx(50));
}

TEST_CASE("the up axis points up and azimuth turns the camera about it", "[io][render]") {
  // Seen from +x (azimuth 0, elevation 0, up z), a point higher in z is higher on the
  // picture (smaller y) and a point at larger y is to the right.
  TriangleMesh mesh;
  mesh.vertices.resize(3, 3);
  mesh.vertices << 0, 0, 0, 0, 1, 0, 0, 0, 1;
  mesh.faces.resize(1, 3);
  mesh.faces << 0, 1, 2;
  MeshViewOptions options;
  options.width = options.height = 100;
  options.azimuth_degrees = 0;
  options.elevation_degrees = 0;
  const MeshRendering r = render_mesh(mesh, std::vector<Rgb>(3, kRed), options);
  const Eigen::Vector3d origin = r.projection.project({0, 0, 0}), along_y = r.projection.project({0, 1, 0}),
                        along_z = r.projection.project({0, 0, 1});
  CHECK(along_y.x() > origin.x() + 50);
  CHECK(along_y.y() == Approx(origin.y()));
  CHECK(along_z.y() < origin.y() - 50);
  CHECK(along_z.x() == Approx(origin.x()));
  // Azimuth 90: the eye on +y; then +x is to the left.
  options.azimuth_degrees = 90;
  const MeshRendering turned = render_mesh(mesh, std::vector<Rgb>(3, kRed), options);
  CHECK(turned.projection.project({1, 0, 0}).x() < turned.projection.project({0, 0, 0}).x());
  options.up_axis = 3;
  CHECK_THROWS_AS(render_mesh(mesh, std::vector<Rgb>(3, kRed), options), InvalidInputException);
}

TEST_CASE("the nearer of two surfaces is drawn, from either side, and visibility agrees", "[io][render]") {
  const TriangleMesh mesh = squares({0.0, 1.0});
  std::vector<Rgb> colours(8, kRed);
  for (int v = 4; v < 8; ++v) colours[v] = kBlue;  // the upper square
  for (bool perspective : {false, true}) {
    INFO("perspective " << perspective);
    MeshViewOptions options = top_view();
    options.perspective = perspective;
    // From `elevation` the square at height `near_z` covers the centre and hides the one at
    // `far_z`. (In perspective the corners see the eye obliquely, so the colour is shaded:
    // compare hues; the upper square is blue.)
    const auto check_nearer = [&](double elevation, double near_z, double far_z) {
      INFO("elevation " << elevation);
      options.elevation_degrees = elevation;
      const MeshRendering r = render_mesh(mesh, colours, options);
      const Rgb seen = r.image.pixel(50, 50);
      const bool upper = near_z > far_z;
      CHECK((upper ? seen.b : seen.r) > 200);
      CHECK((upper ? seen.r : seen.b) == 0);
      CHECK(r.is_visible({0.5, 0.5, near_z}));
      CHECK_FALSE(r.is_visible({0.5, 0.5, far_z}));
    };
    check_nearer(90, 1.0, 0.0);
    check_nearer(-90, 0.0, 1.0);
  }
}

TEST_CASE("headlight shading follows the cosine to the view direction", "[io][render]") {
  const TriangleMesh mesh = squares({0.0});
  MeshViewOptions options = top_view();
  options.elevation_degrees = 30;  // 60 degrees off the normal: shade 0.25 + 0.75 * 0.5
  options.supersampling = 1;
  const MeshRendering r = render_mesh(mesh, std::vector<Rgb>(4, kWhite), options);
  const Rgb centre = r.image.pixel(50, 50);
  CHECK(std::abs(centre.r - 255 * 0.625) <= 1.0);
  CHECK(centre.r == centre.g);
  CHECK_THROWS_AS(render_mesh(mesh, std::vector<Rgb>(3, kWhite), options), InvalidInputException);
}
