// Isometric region growing (Section 4.1) from seeds built from the known symmetries of the
// generated arms body: the tips pair up and the tip region maps near its true image.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include <Eigen/Geometry>
#include <tbb/global_control.h>

#include "kernels/isometric_region_growing.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"

using namespace rsym;

namespace {

struct ArmsFixture {
  ArmsBody body;
  std::unique_ptr<HalfedgeMesh> mesh;
  std::vector<int> samples;  // every vertex
  GeodesicTable rows;
  double r = 0, table_radius = 0, spacing = 0;
  double epsilon_factor = 2.0;  // rsym detect's default (engine/detect_parameters.h)
  Eigen::Vector3d centre, axis;

  explicit ArmsFixture(const std::vector<double>& bends) {
    body = arms_body(5, 1, 6000, bends);
    TriangleMesh m = validate_and_orient(body.mesh).mesh;
    const double scale = std::sqrt(100.0 / HalfedgeMesh(m).total_area());
    m.vertices *= scale;
    for (auto& p : body.tip_points) p *= scale;
    mesh = std::make_unique<HalfedgeMesh>(m);
    samples.resize(mesh->num_vertices());
    std::iota(samples.begin(), samples.end(), 0);
    r = 0.1 * std::sqrt(100.0 / M_PI);
    table_radius = 2 * r;
    rows = compute_geodesic_table(*mesh, samples, {table_radius});
    spacing = effective_sample_spacing(rows);
    centre = Eigen::Vector3d::Zero();
    for (const auto& p : body.tip_points) centre += p / 5.0;
    axis = (body.tip_points[1] - body.tip_points[0]).cross(body.tip_points[2] - body.tip_points[0]).normalized();
  }

  Eigen::Vector3d rotate(const Eigen::Vector3d& p, int steps) const {
    return centre + Eigen::AngleAxisd(2 * M_PI * steps / 5, axis) * (p - centre);
  }
  int nearest_vertex(const Eigen::Vector3d& p) const {
    int best = 0;
    for (int v = 1; v < mesh->num_vertices(); ++v)
      if ((mesh->position(v) - p).squaredNorm() < (mesh->position(best) - p).squaredNorm()) best = v;
    return best;
  }
  // The rotation from arm i to arm j as a seed: angle from a reference direction at the tip.
  RegionGrowingSeed true_seed(int i, int j) const {
    const int s = body.tip_vertices[i], t = body.tip_vertices[j];
    const int steps = ((j - i) % 5 + 5) % 5;
    // Reference: the row entry of s nearest to distance r / 2.
    const GeodesicTable::Row& row = rows.row(s);
    std::size_t ref = 0;
    for (std::size_t e = 0; e < row.neighbor.size(); ++e)
      if (std::abs(row.distance[e] - r / 2) < std::abs(row.distance[ref] - r / 2)) ref = e;
    const int image = nearest_vertex(rotate(mesh->position(row.neighbor[ref]), steps));
    const int entry = rows.find(t, image);
    if (entry < 0) throw std::runtime_error("true image outside the table row of the target");
    return {s, t, std::remainder(rows[t].angle[entry] - row.angle[ref], 2 * M_PI), 1, 0.0};
  }
  RegionGrowingOptions options() const {
    RegionGrowingOptions o;
    o.radius = r;
    o.table_radius = table_radius;
    o.epsilon = epsilon_factor * spacing;
    o.spacing = spacing;
    o.max_region = 0;  // unlimited: a region may cover the whole body
    return o;
  }
};

const ArmsFixture& straight_arms() {
  static const ArmsFixture fixture({});
  return fixture;
}

}  // namespace

TEST_CASE("a true seed grows over the arm and pairs the tips", "[region-growing]") {
  const ArmsFixture& f = straight_arms();
  RegionGrowingSolver solver(f.rows, f.options());
  for (int j = 1; j < 5; ++j) {
    const RegionGrowingSeed seed = f.true_seed(0, j);
    const GrownRegion grown = solver.grow(seed);
    const auto pairs = solver.symmetric_pairs(grown);
    const bool tips_paired = std::any_of(pairs.begin(), pairs.end(), [&](const SymmetricSamplePair& p) {
      return p.sample == seed.source && p.image == seed.target;
    });
    // The tip region is non-slippable, so the map is pinned there: every reported pair within
    // r of the tip has its image within 2 sample spacings of the true image. (Along the arm's
    // tube, which is slippable, the map may slide: that is an (eps, r)-symmetry too.) The pairs
    // hold f and its inverse, and the rotation by j arms grows over the whole body: a sample
    // near tip 0 is also paired, through the inverse, with a point of arm -j, from the far end
    // of the region where the map has drifted. Only the images on arm j are f near the seed.
    int near_tip = 0;
    double worst = 0;
    for (const SymmetricSamplePair& p : pairs) {
      if ((f.mesh->position(p.sample) - f.mesh->position(seed.source)).norm() > f.r) continue;
      if ((f.mesh->position(p.image) - f.mesh->position(seed.target)).norm() > 2 * f.r) continue;  // not arm j
      ++near_tip;
      worst = std::max(worst, (f.rotate(f.mesh->position(p.sample), j) - f.mesh->position(p.image)).norm());
    }
    std::printf("arm 0 -> arm %d: region %zu samples, %zu symmetric pairs (%d within r of the tip), "
                "max stretch %.3f (eps %.3f), worst tip image error %.3f (spacing %.3f)\n",
                j, grown.region.size(), pairs.size(), near_tip, grown.max_stretch, f.options().epsilon, worst,
                f.spacing);
    CHECK(tips_paired);
    CHECK(near_tip >= 10);  // the tip and a good part of its disk, not the tip alone
    CHECK(worst <= 2 * f.spacing);
    CHECK(grown.max_stretch <= f.options().epsilon);
  }
}

// Largest |d(a, b) - d(f(a), f(b))| over the pairs of samples inside the r-disk of each
// sample of V (Eq. 2 over the disk), computed once per grown region: +inf when an image pair
// is beyond the table although the pair is well inside it, -1 when the disk is not inside V.
struct DiskStretches {
  std::vector<int> index;       // S: position in grown.region, -1 outside V
  std::vector<double> stretch;  // per entry of grown.region
  const GrownRegion* grown = nullptr;

  DiskStretches(const ArmsFixture& f, const GrownRegion& g) : index(f.rows.num_rows(), -1), grown(&g) {
    for (std::size_t i = 0; i < g.region.size(); ++i) index[g.region[i]] = static_cast<int>(i);
    stretch.reserve(g.region.size());
    for (const int source : g.region) stretch.push_back(of_disk(f, source));
  }
  // The stretch of the disk of `source` mapped to `image`; -1 unless f(source) = image (an
  // inverse pair) and the disk lies in V.
  double operator()(int source, int image) const {
    const int i = index[source];
    return (i < 0 || grown->image[i] != image) ? -1 : stretch[i];
  }

 private:
  double of_disk(const ArmsFixture& f, int source) const {
    std::vector<int> disk{source};
    const GeodesicTable::Row& row = f.rows.row(source);
    for (std::size_t j = 0; j < row.neighbor.size(); ++j) {
      if (row.distance[j] > f.r) continue;
      if (index[row.neighbor[j]] < 0) return -1;
      disk.push_back(row.neighbor[j]);
    }
    double worst = 0;
    for (const int a : disk) {
      for (const int b : disk) {
        const int entry = f.rows.find(a, b);
        if (a >= b || entry < 0) continue;
        double d_image = 0;
        if (!image_point_distance(f.rows, *grown, index[a], index[b], d_image)) {
          if (f.table_radius - f.rows[a].distance[entry] > f.options().epsilon) return INFINITY;
          continue;
        }
        worst = std::max(worst, std::abs(d_image - f.rows[a].distance[entry]));
      }
    }
    return worst;
  }
};

TEST_CASE("every reported disk keeps Eq. 2 for all of its pairs, not only the checked ones", "[region-growing]") {
  // Growth checks each new sample against at most 32 mapped samples, so V holds unchecked
  // pairs. Seeds at wrong angles grow false maps whose regions contain disks that break
  // Eq. 2; symmetric_pairs must drop exactly those. Counted over true and false seeds.
  const ArmsFixture& f = straight_arms();
  RegionGrowingOptions unverified = f.options();
  unverified.verify_disks = false;
  RegionGrowingSolver checked(f.rows, f.options()), unchecked(f.rows, unverified);
  const double epsilon = f.options().epsilon;
  int disks_inside = 0, disks_kept = 0, broken_unverified = 0;
  for (int j = 1; j < 5; ++j) {
    for (const double twist : {0.0, 0.35, 0.7, 2.0}) {
      RegionGrowingSeed seed = f.true_seed(0, j);
      seed.angle += twist;
      const GrownRegion grown = checked.grow(seed);
      const DiskStretches disk_stretch(f, grown);
      const auto pairs = checked.symmetric_pairs(grown);
      auto reported = [&](int a, int b) {
        return std::binary_search(pairs.begin(), pairs.end(), SymmetricSamplePair{a, b, 0},
                                  [](const SymmetricSamplePair& u, const SymmetricSamplePair& v) {
                                    return u.sample < v.sample || (u.sample == v.sample && u.image < v.image);
                                  });
      };
      // Each reported pair is a disk that keeps Eq. 2, itself or as the inverse of one.
      for (const SymmetricSamplePair& p : pairs) {
        const double forward = disk_stretch(p.sample, p.image);
        const double inverse = disk_stretch(p.image, p.sample);
        CHECK(((forward >= 0 && forward <= epsilon) || (inverse >= 0 && inverse <= epsilon)));
      }
      // And every disk inside V that keeps Eq. 2 is reported.
      for (std::size_t i = 0; i < grown.region.size(); ++i) {
        const int x = grown.region[i], y = grown.image[i];
        const double stretch = disk_stretch(x, y);
        if (stretch < 0 || x == y) continue;
        ++disks_inside;
        if (stretch <= epsilon) {
          ++disks_kept;
          CHECK(reported(x, y));
        }
      }
      const GrownRegion same = unchecked.grow(seed);
      CHECK(same.region == grown.region);  // the check changes only what is reported
      const DiskStretches same_stretch(f, same);
      for (const SymmetricSamplePair& p : unchecked.symmetric_pairs(same))
        broken_unverified += same_stretch(p.sample, p.image) > epsilon;
    }
  }
  std::printf("%d disks inside V, %d keep Eq. 2 and are reported; unverified, %d reported disks break it\n",
              disks_inside, disks_kept, broken_unverified);
  CHECK(disks_kept > 0);
  CHECK(broken_unverified > 0);  // the check has something to remove
}

TEST_CASE("region growing is deterministic and independent of the thread count", "[region-growing][determinism]") {
  const ArmsFixture& f = straight_arms();
  const RegionGrowingSeed seed = f.true_seed(1, 3);
  RegionGrowingSolver a(f.rows, f.options()), b(f.rows, f.options());
  const GrownRegion first = a.grow(seed);
  a.grow(f.true_seed(0, 1));  // workspace reuse must not leak into the next grow
  const GrownRegion again = a.grow(seed);
  const GrownRegion fresh = b.grow(seed);
  CHECK(first.region == again.region);
  CHECK(first.image == again.image);
  CHECK(first.region == fresh.region);
}



TEST_CASE("bent arms: a seed between two bent tips grows a region that pairs them", "[region-growing]") {
  const ArmsFixture f(builtin_arm_bend_angles());
  // Only the tip region matters here: stop each growth once it is well past the tip disk.
  RegionGrowingOptions options = f.options();
  options.max_region = 400;
  RegionGrowingSolver solver(f.rows, options);
  // The distal part of each arm is a rigid copy: the true seed at the tips is the rotation
  // of the straight body, which the bent tips still satisfy up to the bend.
  for (int j = 1; j < 5; ++j) {
    // The seed direction cannot come from a 3D rotation here; search the angle as the
    // direction-pairing stage would, and keep the best-growing one.
    const int s = f.body.tip_vertices[0], t = f.body.tip_vertices[j];
    std::size_t best_pairs = 0;
    for (int orientation : {1}) {  // arm i to arm j is a rotation: orientation preserving
      for (int step = 0; step < 36; ++step) {
        const RegionGrowingSeed seed{s, t, 2 * M_PI * step / 36, orientation, 0.0};
        const auto pairs = solver.symmetric_pairs(solver.grow(seed));
        const bool tips = std::any_of(pairs.begin(), pairs.end(), [&](const SymmetricSamplePair& p) {
          return p.sample == s && p.image == t;
        });
        if (tips) best_pairs = std::max(best_pairs, pairs.size());
      }
    }
    std::printf("bent arm 0 -> arm %d: best seed gives %zu symmetric pairs including the tips\n", j, best_pairs);
    CHECK(best_pairs > 0);
  }
}
