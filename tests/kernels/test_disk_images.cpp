// The images of a point under the mapped disks that contain it, on the generated 5-arm body
// whose rotations and mirrors are known: disk centres near arm tips are paired with their images
// under one of them (both directions, as /discrete/pairs lists them), and the tip, which is no
// centre, must be placed at its image.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <Eigen/Geometry>
#include <tbb/global_control.h>

#include "kernels/disk_images.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"

using namespace rsym;

namespace {

using Isometry = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

// One map of the pairs: an isometry of the body, its orientation, and the arms whose tip regions
// hold its disk centres (r / 2 to 2.5 r from the tip, so the tip itself is no centre).
struct MapSpec {
  Isometry f;
  int orientation;
  std::vector<int> arms;
};

struct Pairs {
  std::vector<int> sample, image, map, orientation;
};

struct ArmsFixture {
  ArmsBody body;
  std::unique_ptr<HalfedgeMesh> mesh;
  GeodesicTable table;
  double r = 0, spacing = 0;

  ArmsFixture() {
    body = arms_body(5, 1, 6000, {});
    TriangleMesh m = validate_and_orient(body.mesh).mesh;
    const double scale = std::sqrt(100.0 / HalfedgeMesh(m).total_area());
    m.vertices *= scale;
    mesh = std::make_unique<HalfedgeMesh>(m);
    std::vector<int> samples(static_cast<std::size_t>(mesh->num_vertices()));
    std::iota(samples.begin(), samples.end(), 0);
    r = 0.1 * std::sqrt(100.0 / M_PI);
    table = compute_geodesic_table(*mesh, samples, {2 * r});
    spacing = effective_sample_spacing(table);
  }
  Eigen::Vector3d tip(int arm) const { return mesh->position(body.tip_vertices[arm]); }
  int nearest_vertex(const Eigen::Vector3d& p) const {
    int best = 0;
    for (int v = 1; v < mesh->num_vertices(); ++v)
      if ((mesh->position(v) - p).squaredNorm() < (mesh->position(best) - p).squaredNorm()) best = v;
    return best;
  }
  std::vector<int> tip_region(int arm, double from, double to) const {
    std::vector<int> region;
    for (int v = 0; v < mesh->num_vertices(); ++v) {
      const double d = (mesh->position(v) - tip(arm)).norm();
      if (d >= from && d <= to) region.push_back(v);
    }
    return region;
  }
  Pairs pairs(const std::vector<MapSpec>& maps) const {
    Pairs p;
    for (std::size_t m = 0; m < maps.size(); ++m) {
      p.orientation.push_back(maps[m].orientation);
      for (const int arm : maps[m].arms)
        for (const int c : tip_region(arm, 0.5 * r, 2.5 * r)) {
          const int image = nearest_vertex(maps[m].f(mesh->position(c)));
          p.sample.insert(p.sample.end(), {c, image});
          p.image.insert(p.image.end(), {image, c});
          p.map.insert(p.map.end(), {static_cast<int>(m), static_cast<int>(m)});
        }
    }
    return p;
  }
  std::vector<std::vector<int>> images(const Pairs& p, const std::vector<int>& queries) const {
    DiskImageOptions options;
    options.radius = r;
    return mapped_disk_images(table, p.sample, p.image, p.map, p.orientation, queries, options);
  }
  // y lies within 2 spacings of the point.
  bool near(int y, const Eigen::Vector3d& p) const { return (mesh->position(y) - p).norm() <= 2 * spacing; }
};

const ArmsFixture& arms() {
  static const ArmsFixture fixture;
  return fixture;
}

Isometry rotation(int steps) {
  return [steps](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(Eigen::AngleAxisd(2 * M_PI * steps / 5, Eigen::Vector3d::UnitZ()) * p);
  };
}

// The mirror in the vertical plane between arms 0 and 1 (at pi / 5): arm 0 <-> arm 1.
Eigen::Vector3d mirror_01(const Eigen::Vector3d& p) {
  const Eigen::Vector3d n(-std::sin(M_PI / 5), std::cos(M_PI / 5), 0);
  return p - 2 * p.dot(n) * n;
}

}  // namespace

TEST_CASE("a point in mapped disks is placed at its image under each map", "[disk-images]") {
  const ArmsFixture& f = arms();
  const Pairs p = f.pairs({{rotation(1), 1, {0}}, {rotation(2), 1, {0}}, {mirror_01, -1, {0}}});
  const int tip0 = f.body.tip_vertices[0];
  REQUIRE(std::find(p.sample.begin(), p.sample.end(), tip0) == p.sample.end());
  // The tip: one image per map, at the rotated tips and (the mirror, orientation reversing) at
  // tip 1 again, so two distinct samples or three.
  const std::vector<int> tip_images = f.images(p, {tip0})[0];
  REQUIRE(tip_images.size() >= 2);
  REQUIRE(tip_images.size() <= 3);
  for (const int y : tip_images) CHECK((f.near(y, f.tip(1)) || f.near(y, f.tip(2))));
  CHECK(std::any_of(tip_images.begin(), tip_images.end(), [&](int y) { return f.near(y, f.tip(1)); }));
  CHECK(std::any_of(tip_images.begin(), tip_images.end(), [&](int y) { return f.near(y, f.tip(2)); }));

  // Every sample within 2.5 r of tip 0: each image within 2 spacings of its image under one of
  // the three maps, and one image near each rotation for nearly all of them.
  const std::vector<int> region = f.tip_region(0, 0.0, 2.5 * f.r);
  const std::vector<std::vector<int>> region_images = f.images(p, region);
  long both = 0;
  for (std::size_t i = 0; i < region.size(); ++i) {
    const Eigen::Vector3d x = f.mesh->position(region[i]);
    const Eigen::Vector3d a = rotation(1)(x), b = rotation(2)(x), c = mirror_01(x);
    bool near_a = false, near_b = false;
    for (const int y : region_images[i]) {
      CHECK((f.near(y, a) || f.near(y, b) || f.near(y, c)));
      near_a = near_a || f.near(y, a);
      near_b = near_b || f.near(y, b);
    }
    CHECK(region_images[i].size() <= 3);
    both += near_a && near_b;
  }
  CHECK(both >= static_cast<long>(0.95 * region.size()));

  // A centre keeps its own pair images exactly; a sample far from every disk has none.
  const int centre = p.sample.front();
  std::vector<int> own;
  for (std::size_t k = 0; k < p.sample.size(); ++k)
    if (p.sample[k] == centre) own.push_back(p.image[k]);
  const std::vector<std::vector<int>> others = f.images(p, {centre, f.nearest_vertex(Eigen::Vector3d::Zero())});
  for (const int y : own) CHECK(std::binary_search(others[0].begin(), others[0].end(), y));
  CHECK(others[1].empty());
}

TEST_CASE("a map's two directions near one point give one image each", "[disk-images]") {
  const ArmsFixture& f = arms();
  // Rotation by one arm with centres at tips 0 and 1: at tip 1, the map's own centres send it
  // to tip 2 and the inverse pairs of tip 0's centres send it back to tip 0.
  const Pairs p = f.pairs({{rotation(1), 1, {0, 1}}});
  const std::vector<int> images = f.images(p, {f.body.tip_vertices[1]})[0];
  REQUIRE(images.size() == 2);
  CHECK(std::any_of(images.begin(), images.end(), [&](int y) { return f.near(y, f.tip(0)); }));
  CHECK(std::any_of(images.begin(), images.end(), [&](int y) { return f.near(y, f.tip(2)); }));
}

TEST_CASE("a map with one centre near a point places nothing there", "[disk-images]") {
  const ArmsFixture& f = arms();
  // One pair 0.6 r from tip 0 (both directions): its rotation is unknown, so the tip gets no
  // image from it; the centre itself keeps its pair image.
  const int tip0 = f.body.tip_vertices[0];
  const std::vector<int> ring = f.tip_region(0, 0.55 * f.r, 0.65 * f.r);
  REQUIRE(!ring.empty());
  const int c = ring.front(), image = f.nearest_vertex(rotation(1)(f.mesh->position(c)));
  const std::vector<std::vector<int>> images = f.images({{c, image}, {image, c}, {0, 0}, {1}}, {tip0, c});
  CHECK(images[0].empty());
  CHECK(images[1] == std::vector<int>{image});
}

TEST_CASE("a point in a single disk of a map takes the map's rotation from that disk's neighbours", "[disk-images]") {
  const ArmsFixture& f = arms();
  // One centre c 0.6 r from tip 0, the others 1.1 r to 1.6 r away: only c's disk contains the
  // tip, and the others (within r of c) give the rotation by one arm.
  const int tip0 = f.body.tip_vertices[0];
  const std::vector<int> ring = f.tip_region(0, 0.55 * f.r, 0.65 * f.r);
  REQUIRE(!ring.empty());
  std::vector<int> centres = {ring.front()};
  for (const int v : f.tip_region(0, 1.1 * f.r, 1.6 * f.r))
    if ((f.mesh->position(v) - f.mesh->position(ring.front())).norm() <= f.r) centres.push_back(v);
  REQUIRE(centres.size() > 3);
  Pairs p;
  p.orientation = {1};
  for (const int c : centres) {
    const int image = f.nearest_vertex(rotation(1)(f.mesh->position(c)));
    p.sample.insert(p.sample.end(), {c, image});
    p.image.insert(p.image.end(), {image, c});
    p.map.insert(p.map.end(), {0, 0});
  }
  const std::vector<int> images = f.images(p, {tip0})[0];
  REQUIRE(images.size() == 1);
  CHECK(f.near(images[0], f.tip(1)));
}

TEST_CASE("mapped disk images do not depend on the thread count", "[disk-images]") {
  const ArmsFixture& f = arms();
  const Pairs p = f.pairs({{rotation(1), 1, {0, 1}}, {mirror_01, -1, {0, 3}}});
  std::vector<int> queries(static_cast<std::size_t>(f.mesh->num_vertices()));
  std::iota(queries.begin(), queries.end(), 0);
  const std::vector<std::vector<int>> all = f.images(p, queries);
  std::vector<std::vector<int>> one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = f.images(p, queries);
  }
  CHECK(all == one);
}

TEST_CASE("mapped_disk_images rejects bad input", "[disk-images]") {
  const ArmsFixture& f = arms();
  DiskImageOptions options;
  options.radius = f.r;
  const auto call = [&](std::vector<int> s, std::vector<int> i, std::vector<int> m, std::vector<int> o,
                        std::vector<int> q, const DiskImageOptions& opt) {
    return mapped_disk_images(f.table, s, i, m, o, q, opt);
  };
  CHECK_THROWS_AS(call({0, 1}, {1}, {0, 0}, {1}, {0}, options), std::invalid_argument);
  CHECK_THROWS_AS(call({0}, {f.table.num_rows()}, {0}, {1}, {0}, options), std::invalid_argument);
  CHECK_THROWS_AS(call({0}, {1}, {1}, {1}, {0}, options), std::invalid_argument);   // no map 1
  CHECK_THROWS_AS(call({0}, {1}, {0}, {0}, {0}, options), std::invalid_argument);   // orientation 0
  CHECK_THROWS_AS(call({0}, {1}, {0}, {1}, {-1}, options), std::invalid_argument);
  DiskImageOptions wide = options;
  wide.radius = f.table.max_distance();  // more than half the table radius
  CHECK_THROWS_AS(call({0}, {1}, {0}, {1}, {0}, wide), std::invalid_argument);
  DiskImageOptions none = options;
  none.max_references = 0;
  CHECK_THROWS_AS(call({0}, {1}, {0}, {1}, {0}, none), std::invalid_argument);
  CHECK(call({}, {}, {}, {}, {0, 1}, options) == std::vector<std::vector<int>>(2));
}
