// The images of a point under the mapped disks that contain it, on the generated 5-arm body
// whose rotations are known: disk centres along arm 0 are paired with their rotated images, and
// the tip, which is no centre, must be placed at the rotated tip.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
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

struct RotatedArms {
  ArmsBody body;
  std::unique_ptr<HalfedgeMesh> mesh;
  GeodesicTable table;
  double r = 0, spacing = 0;
  std::vector<int> pair_sample, pair_image, pair_map;
  std::vector<int> centres;  // the disk centres of both maps (arm 0)

  RotatedArms() {
    body = arms_body(5, 1, 6000, {});
    TriangleMesh m = validate_and_orient(body.mesh).mesh;
    const double scale = std::sqrt(100.0 / HalfedgeMesh(m).total_area());
    m.vertices *= scale;
    for (auto& p : body.tip_points) p *= scale;
    mesh = std::make_unique<HalfedgeMesh>(m);
    std::vector<int> samples(static_cast<std::size_t>(mesh->num_vertices()));
    std::iota(samples.begin(), samples.end(), 0);
    r = 0.1 * std::sqrt(100.0 / M_PI);
    table = compute_geodesic_table(*mesh, samples, {2 * r});
    spacing = effective_sample_spacing(table);
    // Map m (m = 0, 1) is the rotation by m + 1 arms, with disk centres on arm 0 from r / 2 to
    // 2.5 r from the tip (so the tip itself is no centre but lies in the nearest disks), and
    // each pair listed in both directions, as /discrete/pairs lists them.
    const Eigen::Vector3d tip = mesh->position(body.tip_vertices[0]);
    for (int v = 0; v < mesh->num_vertices(); ++v) {
      const double d = (mesh->position(v) - tip).norm();
      if (d >= 0.5 * r && d <= 2.5 * r) centres.push_back(v);
    }
    for (int map = 0; map < 2; ++map)
      for (const int c : centres) {
        const int image = nearest_vertex(rotate(mesh->position(c), map + 1));
        pair_sample.insert(pair_sample.end(), {c, image});
        pair_image.insert(pair_image.end(), {image, c});
        pair_map.insert(pair_map.end(), {map, map});
      }
  }
  Eigen::Vector3d rotate(const Eigen::Vector3d& p, int steps) const {
    return Eigen::AngleAxisd(2 * M_PI * steps / 5, Eigen::Vector3d::UnitZ()) * p;
  }
  int nearest_vertex(const Eigen::Vector3d& p) const {
    int best = 0;
    for (int v = 1; v < mesh->num_vertices(); ++v)
      if ((mesh->position(v) - p).squaredNorm() < (mesh->position(best) - p).squaredNorm()) best = v;
    return best;
  }
  // Distance from sample y to the nearest of the given points.
  double nearest_of(int y, const std::vector<Eigen::Vector3d>& points) const {
    double best = 1e300;
    for (const auto& p : points) best = std::min(best, (mesh->position(y) - p).norm());
    return best;
  }
  std::vector<std::vector<int>> images(const std::vector<int>& queries) const {
    DiskImageOptions options;
    options.radius = r;
    return mapped_disk_images(table, pair_sample, pair_image, pair_map, queries, options);
  }
};

const RotatedArms& rotated_arms() {
  static const RotatedArms fixture;
  return fixture;
}

}  // namespace

TEST_CASE("a point in mapped disks is placed at its image under each map", "[disk-images]") {
  const RotatedArms& f = rotated_arms();
  const int tip0 = f.body.tip_vertices[0];
  const Eigen::Vector3d tip = f.mesh->position(tip0);
  REQUIRE(std::find(f.centres.begin(), f.centres.end(), tip0) == f.centres.end());
  // The tip: one image under each rotation, at the rotated tip.
  const std::vector<std::vector<int>> tip_images = f.images({tip0});
  REQUIRE(tip_images[0].size() == 2);
  const auto near = [&](int y, int steps) { return f.nearest_of(y, {f.rotate(tip, steps)}) <= 2 * f.spacing; };
  const int a = tip_images[0][0], b = tip_images[0][1];
  CHECK(((near(a, 1) && near(b, 2)) || (near(a, 2) && near(b, 1))));

  // Every sample of arm 0 within r of some centre, and none beyond: each image within 2
  // spacings of its rotation by one or two arms.
  std::vector<int> arm;
  for (int v = 0; v < f.mesh->num_vertices(); ++v)
    if ((f.mesh->position(v) - tip).norm() <= 2.5 * f.r) arm.push_back(v);
  const std::vector<std::vector<int>> arm_images = f.images(arm);
  int placed = 0;
  for (std::size_t i = 0; i < arm.size(); ++i) {
    const Eigen::Vector3d p = f.mesh->position(arm[i]);
    for (const int y : arm_images[i]) {
      CHECK(f.nearest_of(y, {f.rotate(p, 1), f.rotate(p, 2)}) <= 2 * f.spacing);
      ++placed;
    }
    CHECK(arm_images[i].size() <= 2);
  }
  CHECK(placed >= static_cast<int>(arm.size()));  // most samples get both images

  // A centre keeps its own pair images exactly; the inverse pairs place the rotated tip back
  // at the tip; a sample far from every disk has no image.
  const int centre = f.centres.front();
  const std::vector<int> expected = {f.nearest_vertex(f.rotate(f.mesh->position(centre), 1)),
                                     f.nearest_vertex(f.rotate(f.mesh->position(centre), 2))};
  const int rotated_tip = f.nearest_vertex(f.rotate(tip, 1));
  const int far = f.nearest_vertex(Eigen::Vector3d::Zero());
  const std::vector<std::vector<int>> others = f.images({centre, rotated_tip, far});
  std::vector<int> sorted_expected = expected;
  std::sort(sorted_expected.begin(), sorted_expected.end());
  CHECK(others[0] == sorted_expected);
  REQUIRE(others[1].size() == 1);
  CHECK((f.mesh->position(others[1][0]) - tip).norm() <= 2 * f.spacing);
  CHECK(others[2].empty());
}

TEST_CASE("mapped disk images do not depend on the thread count", "[disk-images]") {
  const RotatedArms& f = rotated_arms();
  std::vector<int> queries(static_cast<std::size_t>(f.mesh->num_vertices()));
  std::iota(queries.begin(), queries.end(), 0);
  const std::vector<std::vector<int>> all = f.images(queries);
  std::vector<std::vector<int>> one;
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    one = f.images(queries);
  }
  CHECK(all == one);
}

TEST_CASE("mapped_disk_images rejects bad input", "[disk-images]") {
  const RotatedArms& f = rotated_arms();
  DiskImageOptions options;
  options.radius = f.r;
  CHECK_THROWS_AS(mapped_disk_images(f.table, {0, 1}, {1}, {0, 0}, {0}, options), std::invalid_argument);
  CHECK_THROWS_AS(mapped_disk_images(f.table, {0}, {f.table.num_rows()}, {0}, {0}, options), std::invalid_argument);
  CHECK_THROWS_AS(mapped_disk_images(f.table, {0}, {1}, {0}, {-1}, options), std::invalid_argument);
  options.radius = f.table.max_distance();  // more than half the table radius
  CHECK_THROWS_AS(mapped_disk_images(f.table, {0}, {1}, {0}, {0}, options), std::invalid_argument);
  options.radius = f.r;
  options.max_references = 0;
  CHECK_THROWS_AS(mapped_disk_images(f.table, {0}, {1}, {0}, {0}, options), std::invalid_argument);
}
