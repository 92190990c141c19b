// Candidate pairs and region-growing seeds of discrete (eps, r)-symmetries (paper, Section 4.1,
// Eq. 11-13): on arms_body (5 congruent arm tips, straight and bent) every ordered tip pair
// must keep a seed whose tangent alignment is the true one (both orientations: the arms'
// cross-section is mirror symmetric), the pruning must actually prune, and the result must not
// depend on the thread count.
#include <catch2/catch.hpp>

#include <algorithm>
#include <numeric>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <tbb/global_control.h>

#include "kernels/angles.h"
#include "kernels/discrete_candidates.h"
#include "kernels/errors.h"
#include "kernels/geodesic_ring_profile.h"
#include "kernels/geodesic_table.h"
#include "kernels/mesh_validation.h"
#include "kernels/shape_generators.h"
#include "tests/support/test_meshes.h"

using namespace rsym;

using rsym::testing::mesh_area;

namespace {



double wrap(double a) {
  a = std::fmod(a, 2 * kPi);
  return a < 0 ? a + 2 * kPi : a;
}
double gap(double a, double b) {
  const double d = wrap(a - b);
  return std::min(d, 2 * kPi - d);
}

// arms_body validated, scaled to area 100, every vertex a sample, the geodesic rows (R_t = 2 r)
// and the candidates: the samples within r / 2 of a tip.
struct Setup {
  std::unique_ptr<HalfedgeMesh> mesh;
  std::vector<double> bends;
  std::vector<int> tips;  // vertex (= sample) of each arm tip
  std::vector<int> sample_vertex;
  GeodesicTable rows;
  std::vector<int> candidates;
  double r = 0;
};

Setup make_setup(const std::vector<double>& bends) {
  Setup s;
  s.bends = bends;
  const ArmsBody ab = arms_body(5, 1, 6000, bends);
  const MeshValidationResult valid = validate_and_orient(ab.mesh);
  TriangleMesh m = valid.mesh;
  m.vertices *= std::sqrt(100.0 / mesh_area(m));
  s.mesh = std::make_unique<HalfedgeMesh>(m);
  std::vector<int> inverse(ab.mesh.num_vertices(), -1);
  for (std::size_t i = 0; i < valid.original_vertex.size(); ++i) inverse[valid.original_vertex[i]] = static_cast<int>(i);
  for (int t : ab.tip_vertices) s.tips.push_back(inverse[t]);
  s.r = 0.1 * std::sqrt(100.0 / kPi);
  s.sample_vertex.resize(s.mesh->num_vertices());
  for (int v = 0; v < s.mesh->num_vertices(); ++v) s.sample_vertex[v] = v;
  s.rows = compute_geodesic_table(*s.mesh, s.sample_vertex, {2 * s.r});
  LocalGeodesicSolver solver(*s.mesh);
  for (int tip : s.tips) {
    solver.solve(tip, 0.5 * s.r);
    for (int v : solver.reached())
      if (solver.distance(v) <= 0.5 * s.r) s.candidates.push_back(v);
  }
  std::sort(s.candidates.begin(), s.candidates.end());
  return s;
}

// Linear part of the true isometry from arm i to arm j on tangent vectors: undo arm i's bend
// (rotation about its sideways axis ey_i by -theta_i, see ArmsField::from_straight), rotate
// about z by 2 pi (j - i) / 5, apply arm j's bend; mirrored: first reflect across arm i's
// vertical mid-plane (the egg cross-section's mirror; it commutes with the bend).
Eigen::Matrix3d true_map(const Setup& s, int i, int j, int orientation) {
  auto bend = [&](int a) {
    const double ang = 2 * kPi * a / 5;
    const double theta = a < static_cast<int>(s.bends.size()) ? s.bends[a] : 0.0;
    return Eigen::AngleAxisd(-theta, Eigen::Vector3d(-std::sin(ang), std::cos(ang), 0)).toRotationMatrix();
  };
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(2 * kPi * (j - i) / 5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Matrix3d l = bend(j) * rz * bend(i).transpose();
  if (orientation < 0) {
    const double ang = 2 * kPi * i / 5;
    const Eigen::Vector3d ey(-std::sin(ang), std::cos(ang), 0);
    l = l * (Eigen::Matrix3d::Identity() - 2 * ey * ey.transpose());
  }
  return l;
}

// The seed angle of the true map for (source vertex, target vertex): circular mean over 8
// reference tangent vectors w of theta_t(L w) - orientation * theta_s(w).
double true_angle(const Setup& s, int sv, int tv, const Eigen::Matrix3d& l, int orientation) {
  Eigen::Vector3d e1, e2;
  s.mesh->tangent_axes(sv, e1, e2);
  double cx = 0, cy = 0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d w = std::cos(k * kPi / 4) * e1 + std::sin(k * kPi / 4) * e2;
    const double a = s.mesh->tangent_angle_of_vector(tv, l * w) - orientation * s.mesh->tangent_angle_of_vector(sv, w);
    cx += std::cos(a);
    cy += std::sin(a);
  }
  return wrap(std::atan2(cy, cx));
}

// Geodesic distance between two samples from the table (0 for equal, +inf beyond 2 r).
double table_distance(const Setup& s, int a, int b) {
  if (a == b) return 0;
  const GeodesicTable::Row& row = s.rows.row(a);
  auto it = std::lower_bound(row.neighbor.begin(), row.neighbor.end(), b);
  if (it == row.neighbor.end() || *it != b) return 1e300;
  return row.distance[it - row.neighbor.begin()];
}

// Built once for the test cases that use the straight arms.
const Setup& straight_setup() {
  static const Setup s = make_setup({});
  return s;
}

// The options of these cases: tau 0.07 (the straight and bent tips' tip-tip WKS
// distances are <= 0.03, tip-other >= 0.14; 0.07 is the geometric middle) and 4 alignments
// per pair and orientation.
DiscreteCandidatesOptions default_options(const Setup& s) {
  DiscreteCandidatesOptions options;
  options.radius = s.r;
  options.max_descriptor_distance = 0.07;
  options.max_directions_per_pair = 4;
  return options;
}

// For every ordered tip pair and orientation: the smallest angle error over the seeds whose
// source is within one sample spacing of tip i and whose target is within r / 2 of tip j
// (match_separation: the kept target of a source is the best match within r / 2).
void check_tip_pairs(const Setup& s, const DiscreteCandidates& c, const char* label) {
  const double spacing = 1.5 * s.mesh->mean_edge_length();
  double worst[2] = {0, 0};
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) {
      if (i == j) continue;
      for (int orientation : {+1, -1}) {
        const Eigen::Matrix3d l = true_map(s, i, j, orientation);
        double best = 1e300;
        int count = 0;
        for (const RegionGrowingSeed& seed : c.seeds) {
          if (seed.orientation != orientation) continue;
          if (table_distance(s, seed.source, s.tips[i]) > spacing) continue;
          if (table_distance(s, seed.target, s.tips[j]) > 0.5 * s.r) continue;
          ++count;
          best = std::min(best, gap(seed.angle, true_angle(s, seed.source, seed.target, l, orientation)));
        }
        const double deg = best * 180 / kPi;
        std::printf("%s tips %d -> %d orientation %+d: %3d seeds, best angle error %6.2f deg\n", label, i, j,
                    orientation, count, count ? deg : -1.0);
        CHECK(count > 0);
        CHECK(deg < 15.0);
        worst[orientation < 0] = std::max(worst[orientation < 0], deg);
      }
    }
  std::printf("%s worst tip-pair angle error: orientation +1 %.2f deg, -1 %.2f deg\n", label, worst[0], worst[1]);
}

void print_counts(const DiscreteCandidates& c, const char* label, double seconds) {
  std::printf(
      "%s candidates %zu (no descriptor %d): pairs considered %lld, WKS <= tau %lld, k best %lld, "
      "after point pruning %zu; direction pairs %lld, clusters %lld, seeds %zu  (%.2f s)\n",
      label, c.candidate_samples.size(), c.candidates_without_descriptor, c.pairs_considered, c.pairs_within_tau,
      c.pairs_best_k, c.pairs_after_descriptor.size(), c.direction_pairs, c.angle_clusters, c.seeds.size(), seconds);
}

DiscreteCandidates timed_run(const Setup& s, const DiscreteCandidatesOptions& options, const char* label) {
  const auto t0 = std::chrono::steady_clock::now();
  DiscreteCandidates c = find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, s.candidates, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  print_counts(c, label, seconds);
  return c;
}

}  // namespace

TEST_CASE("discrete candidates: every tip pair keeps a seed with the true alignment (straight arms)",
          "[discrete_candidates]") {
  const Setup& s = straight_setup();
  REQUIRE(s.tips.size() == 5);
  const DiscreteCandidates c = timed_run(s, default_options(s), "straight");
  check_tip_pairs(s, c, "straight");

  // Pruning counts.
  const long long kept = static_cast<long long>(c.pairs_after_descriptor.size());
  CHECK(c.pairs_considered > kept);
  CHECK(kept > 0);
  CHECK(static_cast<long long>(c.seeds.size()) <= 2LL * default_options(s).max_directions_per_pair * kept);
  // Ordering and symmetry of the kept pairs; no pair closer than 2 r.
  for (std::size_t p = 1; p < c.pairs_after_descriptor.size(); ++p) {
    const CandidatePair& a = c.pairs_after_descriptor[p - 1];
    const CandidatePair& b = c.pairs_after_descriptor[p];
    CHECK((a.source < b.source || (a.source == b.source && a.target < b.target)));
  }
  for (const CandidatePair& p : c.pairs_after_descriptor) {
    CHECK(table_distance(s, p.source, p.target) > 2 * s.r);
    CHECK(p.descriptor_distance <= 0.07);
    CHECK(p.context_distance == 0.0);  // off by default in the kernel's options
    CHECK(std::binary_search(c.pairs_after_descriptor.begin(), c.pairs_after_descriptor.end(),
                             CandidatePair{p.target, p.source, 0}, [](const CandidatePair& x, const CandidatePair& y) {
                               return x.source != y.source ? x.source < y.source : x.target < y.target;
                             }));
  }
  for (const RegionGrowingSeed& seed : c.seeds) {
    CHECK((seed.orientation == 1 || seed.orientation == -1));
    CHECK(seed.angle >= 0);
    CHECK(seed.angle < 2 * kPi);
  }
}

TEST_CASE("discrete candidates: bent arms (intrinsically identical tips)", "[discrete_candidates]") {
  const Setup s = make_setup(builtin_arm_bend_angles());
  const DiscreteCandidates c = timed_run(s, default_options(s), "bent");
  check_tip_pairs(s, c, "bent");
  CHECK(c.pairs_considered > static_cast<long long>(c.pairs_after_descriptor.size()));
  CHECK(!c.pairs_after_descriptor.empty());
}

// One source per arm, at a different place on each (distance (0.15 + 0.08 i) r from tip i): no
// source is the image of another, which is what thinning candidates to r apart produces. The
// kept pairs of each source must then reach, on every other arm, the sample nearest its true
// image (straight arms: rotation about z by 2 pi (j - i) / 5, or its mirror across arm j's
// vertical mid-plane). Against dense targets (every sample within r / 2 of a tip) they do, to
// within 2 edges (the WKS localizes no better); against the sources alone they cannot.
TEST_CASE("discrete candidates: sparse sources find the true images among dense targets", "[discrete_candidates]") {
  const Setup& s = straight_setup();
  const double edge = s.mesh->mean_edge_length();
  LocalGeodesicSolver solver(*s.mesh);
  std::vector<int> sources;
  for (int i = 0; i < 5; ++i) {
    const double wanted = (0.15 + 0.08 * i) * s.r;
    solver.solve(s.tips[i], 0.5 * s.r);
    int best = -1;
    for (int v : solver.reached())
      if (best < 0 || std::abs(solver.distance(v) - wanted) < std::abs(solver.distance(best) - wanted)) best = v;
    sources.push_back(best);
  }
  // The sample of tip j's r / 2 disk nearest a point.
  auto nearest_on_arm = [&](int j, const Eigen::Vector3d& p) {
    int best = -1;
    for (int v : s.candidates)
      if (table_distance(s, v, s.tips[j]) <= 0.5 * s.r &&
          (best < 0 || (s.mesh->position(v) - p).norm() < (s.mesh->position(best) - p).norm()))
        best = v;
    return best;
  };
  // Per ordered arm pair: the distance (edges) from the true image to the nearest kept target.
  auto image_errors = [&](const DiscreteCandidates& c) {
    std::vector<double> errors;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j) {
        if (i == j) continue;
        const double aj = 2 * kPi * j / 5;
        const Eigen::Vector3d image = Eigen::AngleAxisd(2 * kPi * (j - i) / 5, Eigen::Vector3d::UnitZ()) *
                                      s.mesh->position(sources[i]);
        const Eigen::Vector3d ey(-std::sin(aj), std::cos(aj), 0);
        const Eigen::Vector3d mirrored = image - 2 * ey.dot(image) * ey;
        const int true_images[2] = {nearest_on_arm(j, image), nearest_on_arm(j, mirrored)};
        double nearest = 1e300;
        for (const CandidatePair& p : c.pairs_after_descriptor)
          if (p.source == sources[i])
            for (int t : true_images) nearest = std::min(nearest, table_distance(s, p.target, t));
        errors.push_back(nearest / edge);
      }
    return errors;
  };
  auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  std::vector<int> sorted_sources = sources;
  std::sort(sorted_sources.begin(), sorted_sources.end());
  const DiscreteCandidates dense =
      find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, sorted_sources, default_options(s), s.candidates);
  CHECK(dense.target_samples == static_cast<int>(s.candidates.size()));
  const std::vector<double> dense_errors = image_errors(dense);
  const std::vector<double> sparse_errors =
      image_errors(find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, sorted_sources, default_options(s)));
  const double dense_worst = *std::max_element(dense_errors.begin(), dense_errors.end());
  std::printf("sparse sources, nearest kept target to the true image: dense targets mean %.2f, worst %.2f edges; "
              "the sources alone mean %.2f, worst %.2f edges\n", mean(dense_errors), dense_worst,
              mean(sparse_errors), *std::max_element(sparse_errors.begin(), sparse_errors.end()));
  CHECK(dense_worst <= 2.0);
  CHECK(mean(dense_errors) < 0.5 * mean(sparse_errors));
}

TEST_CASE("discrete candidates: deterministic for any thread count, with or without progress", "[discrete_candidates]") {
  const Setup& s = straight_setup();
  DiscreteCandidatesOptions options = default_options(s);
  options.context_radius = 2 * s.r;
  DiscreteCandidates one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, s.candidates, options);
  }
  DiscreteCandidatesProgress progress;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, s.candidates, options, {}, &progress);
  }
  // The progress counters end at the last step with all of its work done: one alignment job
  // per kept pair. (Watching them does not change the result: `two` is compared with `one`.)
  CHECK(progress.step == 3);
  CHECK(progress.total == static_cast<long long>(two.pairs_after_descriptor.size()));
  CHECK(progress.done == progress.total);
  REQUIRE(one.seeds.size() == two.seeds.size());
  for (std::size_t k = 0; k < one.seeds.size(); ++k) {
    CHECK(one.seeds[k].source == two.seeds[k].source);
    CHECK(one.seeds[k].target == two.seeds[k].target);
    CHECK(one.seeds[k].orientation == two.seeds[k].orientation);
    CHECK(one.seeds[k].angle == two.seeds[k].angle);
    CHECK(one.seeds[k].descriptor_distance == two.seeds[k].descriptor_distance);
    CHECK(one.seeds[k].context_distance == two.seeds[k].context_distance);
  }
  CHECK(one.pairs_considered == two.pairs_considered);
  CHECK(one.direction_pairs == two.direction_pairs);
}

// The context distance (kernels/geodesic_ring_profile.h) of every kept pair is that of its two
// samples' ring profiles over R_t. (It tells apart which part of a shape a sample lies on, not
// where on one part: on these tips, pairs at corresponding places average 0.053 and pairs
// offset by r/4 or more 0.057, where the WKS differs by 1.6x. So it orders seeds and never
// prunes.)
TEST_CASE("discrete candidates: the context distance of the kept pairs", "[discrete_candidates]") {
  const Setup& s = straight_setup();
  DiscreteCandidatesOptions options = default_options(s);
  options.context_radius = 2 * s.r;
  const DiscreteCandidates c = timed_run(s, options, "straight, context");
  REQUIRE(!c.pairs_after_descriptor.empty());
  int positive = 0;
  for (const CandidatePair& p : c.pairs_after_descriptor) {
    const double expected = ring_profile_distance(geodesic_ring_profile(s.rows[p.source], 2 * s.r, 8),
                                                  geodesic_ring_profile(s.rows[p.target], 2 * s.r, 8));
    CHECK(p.context_distance == expected);
    positive += p.context_distance > 0;
  }
  CHECK(positive > 0);
  // Every seed carries its pair's context distance.
  for (const RegionGrowingSeed& seed : c.seeds) {
    const auto it = std::lower_bound(c.pairs_after_descriptor.begin(), c.pairs_after_descriptor.end(),
                                     CandidatePair{seed.source, seed.target, 0},
                                     [](const CandidatePair& x, const CandidatePair& y) {
                                       return x.source != y.source ? x.source < y.source : x.target < y.target;
                                     });
    REQUIRE(it != c.pairs_after_descriptor.end());
    CHECK(seed.context_distance == it->context_distance);
  }
  options.context_rings = 0;
  CHECK_THROWS_AS(find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, s.candidates, options),
                  InvalidInputException);
}

TEST_CASE("discrete candidates: invalid options and empty input", "[discrete_candidates]") {
  const Setup& s = straight_setup();
  DiscreteCandidatesOptions options;
  CHECK_THROWS(find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, s.candidates, options));  // radius 0
  options.radius = s.r;
  const DiscreteCandidates empty = find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, {}, options);
  CHECK(empty.seeds.empty());
  CHECK(empty.pairs_considered == 0);
  CHECK_THROWS(find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, {-1}, options));
}

// Measurement (hidden; run with "[.diag]"): for the kept pairs (s, t) whose target is within one
// edge of the true image of s, the rank of the first seed within 15 degrees of the true angle.
TEST_CASE("discrete candidates: rank of the true alignment", "[.diag]") {
  const Setup& s = straight_setup();
  DiscreteCandidatesOptions options = default_options(s);
  const DiscreteCandidates c = find_discrete_candidates(*s.mesh, s.sample_vertex, s.rows, s.candidates, options);
  const HalfedgeMesh& mesh = *s.mesh;
  auto nearest = [&](const Eigen::Vector3d& p) {
    int best = 0;
    for (int v = 0; v < mesh.num_vertices(); ++v)
      if ((mesh.position(v) - p).squaredNorm() < (mesh.position(best) - p).squaredNorm()) best = v;
    return best;
  };
  auto tip_of = [&](int v) {
    for (int i = 0; i < 5; ++i)
      if (table_distance(s, v, s.tips[i]) <= 0.5 * s.r + 1e-9) return i;
    return -1;
  };
  const double h = mesh.mean_edge_length();
  int hist[2][6] = {};
  std::vector<double> true_mismatch, true_dd, false_dd;
  int true_pairs = 0;
  for (std::size_t p = 0; p < c.pairs_after_descriptor.size(); ++p) {
    const CandidatePair& pr = c.pairs_after_descriptor[p];
    const int i = tip_of(pr.source), j = tip_of(pr.target);
    if (i < 0 || j < 0) continue;
    for (int o : {1, -1}) {
      const Eigen::Matrix3d l = true_map(s, i, j, o);
      const int image = nearest(l * mesh.position(pr.source));
      const bool is_true = table_distance(s, image, pr.target) <= 1.01 * h;
      if (!is_true) { false_dd.push_back(pr.descriptor_distance); continue; }
      ++true_pairs;
      true_dd.push_back(pr.descriptor_distance);
      const double ta = true_angle(s, pr.source, pr.target, l, o);
      int rank = 0, found = 1000;
      for (const RegionGrowingSeed& seed : c.seeds) {
        if (seed.source != pr.source || seed.target != pr.target || seed.orientation != o) continue;
        if (gap(seed.angle, ta) * 180 / kPi < 15) { found = rank; true_mismatch.push_back(seed.direction_distance); break; }
        ++rank;
      }
      hist[o < 0][found >= 1000 ? 5 : std::min(found, 4)]++;
    }
  }
  std::printf("true (pair, orientation) %d\n", true_pairs);
  for (int o = 0; o < 2; ++o)
    std::printf("orientation %s rank of correct seed: 0:%d 1:%d 2:%d 3:%d 4+:%d none:%d\n", o ? "-1" : "+1", hist[o][0],
                hist[o][1], hist[o][2], hist[o][3], hist[o][4], hist[o][5]);
  std::sort(true_mismatch.begin(), true_mismatch.end());
  if (!true_mismatch.empty())
    std::printf("true seed mismatch: median %.3f  90%% %.3f max %.3f\n", true_mismatch[true_mismatch.size() / 2],
                true_mismatch[true_mismatch.size() * 9 / 10], true_mismatch.back());
  std::vector<double> all_mm;
  for (const auto& seed : c.seeds) all_mm.push_back(seed.direction_distance);
  std::sort(all_mm.begin(), all_mm.end());
  std::printf("all seed mismatch: median %.3f 90%% %.3f\n", all_mm[all_mm.size() / 2], all_mm[all_mm.size() * 9 / 10]);
}
