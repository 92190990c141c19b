// Ground-truth evaluation (Kim et al.'s protocol) on generated shapes whose geodesics are known:
// a flat patch (geodesic = straight segment, which the solver reproduces exactly) mirrored
// about x = 1, and the unit sphere mirrored about z = 0 (great-circle distances).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <tbb/global_control.h>

#include "kernels/halfedge_mesh.h"
#include "kernels/nearest_sample.h"
#include "kernels/shape_generators.h"
#include "kernels/symmetry_evaluation.h"

using namespace rsym;

namespace {

int nearest_vertex(const TriangleMesh& mesh, const Eigen::Vector3d& point) {
  int best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const double d = (mesh.vertices.row(v).transpose() - point).squaredNorm();
    if (d < best_distance) best_distance = d, best = v;
  }
  return best;
}

Eigen::Vector3d position(const TriangleMesh& mesh, int v) { return mesh.vertices.row(v).transpose(); }

std::vector<int> every_vertex(const TriangleMesh& mesh) {
  std::vector<int> samples(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) samples[v] = v;
  return samples;
}

// The flat 2 x 1 patch, every vertex a sample, truth = the mirror x -> 2 - x for the vertices
// left of x = 0.9 (their mirrors stay right of 1.1, so a shift back by < 0.3 stays inside).
struct MirroredPlane {
  TriangleMesh mesh = plane_patch(2.0, 1.0, 4000);
  HalfedgeMesh halfedge{mesh};
  std::vector<int> samples = every_vertex(mesh);
  std::vector<std::uint8_t> slippability = std::vector<std::uint8_t>(mesh.num_vertices(), 3);
  std::vector<std::array<int, 2>> truth;
  MirroredPlane() {
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const Eigen::Vector3d p = position(mesh, v);
      if (p.x() < 0.9) truth.push_back({v, nearest_vertex(mesh, Eigen::Vector3d(2 - p.x(), p.y(), 0))});
    }
  }
  double sqrt_area() const { return std::sqrt(2.0); }
};

}  // namespace

TEST_CASE("exact mirror images have error 0 and full recall", "[symmetry_evaluation]") {
  MirroredPlane plane;
  std::vector<std::vector<int>> images(plane.samples.size());
  for (const auto& [x, tx] : plane.truth) images[x].push_back(tx);
  const SymmetryEvaluationResult result =
      evaluate_symmetry(plane.halfedge, plane.truth, plane.samples, plane.slippability, images);
  REQUIRE(result.error.size() == plane.truth.size());
  CHECK(result.sqrt_area == Approx(plane.sqrt_area()).epsilon(1e-12));
  for (double e : result.error) CHECK(e == 0.0);
  for (double f : result.recall.overall.fraction) CHECK(f == 1.0);
  CHECK(result.recall.overall.pairs == static_cast<long>(plane.truth.size()));
  CHECK(result.recall.by_slippability[3].pairs == result.recall.overall.pairs);
  CHECK(std::isnan(result.recall.by_slippability[0].fraction[0]));  // no 0-slippable pair
  CHECK(result.recall.curve_thresholds.front() == 0.0);
  CHECK(result.recall.curve_thresholds.back() == Approx(0.25));
  CHECK(result.recall.overall.curve_fraction.front() == 1.0);
}

TEST_CASE("images shifted by known distances switch the recall at the right thresholds",
          "[symmetry_evaluation]") {
  MirroredPlane plane;
  // Pair i's image is T(x) moved back along -x by 0.025, 0.075 or 0.15 sqrt(area) (i mod 3),
  // snapped to the nearest vertex (edges ~0.034, so the snap moves it by < 0.014 sqrt(area)):
  // errors fall below 0.05, between 0.05 and 0.1, and between 0.1 and 0.2.
  const double shifts[3] = {0.025, 0.075, 0.15};
  std::vector<std::vector<int>> images(plane.samples.size());
  std::vector<double> expected(plane.truth.size());
  long group_count[3] = {0, 0, 0};
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    const auto [x, tx] = plane.truth[i];
    const Eigen::Vector3d target = position(plane.mesh, tx);
    const int image = nearest_vertex(plane.mesh, target - Eigen::Vector3d(shifts[i % 3] * plane.sqrt_area(), 0, 0));
    images[x].push_back(image);
    // Slippability by group, to check the per-class split.
    plane.slippability[x] = static_cast<std::uint8_t>(i % 3);
    expected[i] = (position(plane.mesh, image) - target).norm() / plane.sqrt_area();
    ++group_count[i % 3];
  }
  const SymmetryEvaluationResult result =
      evaluate_symmetry(plane.halfedge, plane.truth, plane.samples, plane.slippability, images);
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    INFO("pair " << i);
    CHECK(result.error[i] == Approx(expected[i]).epsilon(1e-6).margin(1e-9));
    CHECK(result.slippability[i] == i % 3);
  }
  const double n = static_cast<double>(plane.truth.size());
  const RecallSummary& all = result.recall.overall;
  CHECK(all.fraction[0] == Approx(group_count[0] / n));
  CHECK(all.fraction[1] == Approx((group_count[0] + group_count[1]) / n));
  CHECK(all.fraction[2] == 1.0);
  // Each class holds one shift group: recall is 0 or 1 at each threshold.
  const auto& by_class = result.recall.by_slippability;
  CHECK(by_class[0].fraction == std::vector<double>{1, 1, 1});
  CHECK(by_class[1].fraction == std::vector<double>{0, 1, 1});
  CHECK(by_class[2].fraction == std::vector<double>{0, 0, 1});
  CHECK(by_class[3].pairs == 0);
  // The curve is non-decreasing and reaches 1 by 0.2.
  for (std::size_t k = 1; k < all.curve_fraction.size(); ++k) CHECK(all.curve_fraction[k] >= all.curve_fraction[k - 1]);
  CHECK(all.curve_fraction.front() == 0.0);
  CHECK(all.curve_fraction[40] == 1.0);  // threshold 0.2
}

TEST_CASE("no images, far images and the best of several", "[symmetry_evaluation]") {
  MirroredPlane plane;
  std::vector<std::vector<int>> none(plane.samples.size());
  const SymmetryEvaluationResult empty =
      evaluate_symmetry(plane.halfedge, plane.truth, plane.samples, plane.slippability, none);
  for (double e : empty.error) CHECK(std::isinf(e));
  for (double f : empty.recall.overall.fraction) CHECK(f == 0.0);
  CHECK(empty.geodesic_solves == 0);

  // x itself (distance |x - T(x)| >= 0.2 >= 0.14 sqrt(area)) plus a vertex 0.075 sqrt(area)
  // from T(x): the error is that of the closer prediction; x alone is out of reach or above 0.1.
  std::vector<std::vector<int>> images(plane.samples.size()), far_only(plane.samples.size());
  std::vector<double> expected(plane.truth.size());
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    const auto [x, tx] = plane.truth[i];
    const Eigen::Vector3d target = position(plane.mesh, tx);
    const int near = nearest_vertex(plane.mesh, target - Eigen::Vector3d(0, 0.075 * plane.sqrt_area(), 0) *
                                                            (target.y() > 0.5 ? 1 : -1));
    images[x] = {x, near};
    far_only[x] = {x};
    expected[i] = (position(plane.mesh, near) - target).norm() / plane.sqrt_area();
  }
  const SymmetryEvaluationResult best =
      evaluate_symmetry(plane.halfedge, plane.truth, plane.samples, plane.slippability, images);
  const SymmetryEvaluationResult far =
      evaluate_symmetry(plane.halfedge, plane.truth, plane.samples, plane.slippability, far_only);
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    INFO("pair " << i);
    CHECK(best.error[i] == Approx(expected[i]).epsilon(1e-6));
    const auto [x, tx] = plane.truth[i];
    const double d = (position(plane.mesh, x) - position(plane.mesh, tx)).norm() / plane.sqrt_area();
    if (d > best.max_error) CHECK(std::isinf(far.error[i]));
    else CHECK(far.error[i] == Approx(d).epsilon(1e-6));
  }
}

TEST_CASE("a vertex that is not a sample is judged by its nearest sample's images", "[symmetry_evaluation]") {
  MirroredPlane plane;
  // Samples: every other vertex. Images of each sample: the exact mirror of the sample.
  std::vector<int> samples;
  for (int v = 0; v < plane.mesh.num_vertices(); v += 2) samples.push_back(v);
  const std::vector<int> nearest = nearest_sample_of_vertex(plane.halfedge, samples);
  std::vector<std::vector<int>> images(samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Eigen::Vector3d p = position(plane.mesh, samples[s]);
    images[s].push_back(nearest[nearest_vertex(plane.mesh, Eigen::Vector3d(2 - p.x(), p.y(), 0))]);
  }
  const std::vector<std::uint8_t> slippability(samples.size(), 0);
  const SymmetryEvaluationResult result = evaluate_symmetry(plane.halfedge, plane.truth, samples, slippability, images);
  double max_error = 0;
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    CHECK(result.source_sample[i] == nearest[plane.truth[i][0]]);
    CHECK(result.slippability[i] == 0);
    max_error = std::max(max_error, result.error[i]);
  }
  // The error is then a few edge lengths at most (sample spacing and mirror snapping), far
  // below the first threshold, but not 0 everywhere.
  CHECK(max_error > 0);
  CHECK(max_error < 0.05);
  CHECK(result.recall.by_slippability[0].fraction[0] == 1.0);
}

TEST_CASE("geodesic errors on the sphere follow great circles; thread count does not matter",
          "[symmetry_evaluation]") {
  const TriangleMesh mesh = icosphere(1.0, 3000);
  const HalfedgeMesh halfedge(mesh);
  const std::vector<int> samples = every_vertex(mesh);
  const std::vector<std::uint8_t> slippability(samples.size(), 3);
  // Truth: z -> -z for the northern vertices. Prediction: T(x) rotated about z by an angle
  // that moves it ~0.1 sqrt(area) along its latitude (capped for vertices near the pole).
  std::vector<std::array<int, 2>> truth;
  std::vector<std::vector<int>> images(samples.size());
  std::vector<double> expected;
  const double sqrt_area = std::sqrt(halfedge.total_area());
  for (int v = 0; v < mesh.num_vertices(); v += 3) {
    const Eigen::Vector3d p = position(mesh, v);
    if (p.z() < 0.2 || p.z() > 0.8) continue;
    const int tx = nearest_vertex(mesh, Eigen::Vector3d(p.x(), p.y(), -p.z()));
    const Eigen::Vector3d t = position(mesh, tx);
    const double latitude_radius = std::hypot(t.x(), t.y());
    const double angle = 0.1 * sqrt_area / latitude_radius;
    const Eigen::Vector3d rotated(std::cos(angle) * t.x() - std::sin(angle) * t.y(),
                                  std::sin(angle) * t.x() + std::cos(angle) * t.y(), t.z());
    const int image = nearest_vertex(mesh, rotated);
    truth.push_back({v, tx});
    images[v].push_back(image);
    const Eigen::Vector3d a = t.normalized(), b = position(mesh, image).normalized();
    expected.push_back(std::atan2(a.cross(b).norm(), a.dot(b)) / sqrt_area);
  }
  REQUIRE(truth.size() > 100);
  const SymmetryEvaluationResult result = evaluate_symmetry(halfedge, truth, samples, slippability, images);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    INFO("pair " << i);
    // Mesh geodesics are slightly longer than great circles (the polyhedron's chords, the
    // second-order solver); 3 % bounds both here.
    CHECK(result.error[i] == Approx(expected[i]).epsilon(0.03));
  }
  SymmetryEvaluationResult serial;
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    serial = evaluate_symmetry(halfedge, truth, samples, slippability, images);
  }
  CHECK(serial.error == result.error);
  CHECK(serial.geodesic_solves == result.geodesic_solves);
}

TEST_CASE("summarize_recall pools pairs by class", "[symmetry_evaluation]") {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> error = {0.0, 0.04, 0.06, 0.15, inf, 0.05, 0.3};
  const std::vector<std::uint8_t> classes = {0, 0, 0, 1, 1, 2, kNoSlippability};
  const SymmetryRecall recall = summarize_recall(error, classes);
  CHECK(recall.overall.pairs == 7);
  CHECK(recall.overall.fraction == std::vector<double>{3 / 7.0, 4 / 7.0, 5 / 7.0});
  CHECK(recall.by_slippability[0].fraction == std::vector<double>{2 / 3.0, 1, 1});
  CHECK(recall.by_slippability[1].fraction == std::vector<double>{0, 0, 0.5});
  CHECK(recall.by_slippability[2].fraction == std::vector<double>{1, 1, 1});  // 0.05 counts as within
  CHECK(recall.by_slippability[3].pairs == 0);
  CHECK(std::isnan(recall.by_slippability[3].fraction[2]));
  CHECK_THROWS_AS(summarize_recall({0.1}, {}), std::invalid_argument);
}

TEST_CASE("one prediction per pair: known distances, -1 is +inf, keys deduplicated, any thread count",
          "[symmetry_evaluation]") {
  MirroredPlane plane;
  // Prediction i: T(x) moved along -x by 0.025, 0.075 or 0.15 sqrt(area) (i mod 4 < 3), or
  // none (i mod 4 == 3). On the flat patch the geodesic is the straight segment.
  const double shifts[3] = {0.025, 0.075, 0.15};
  std::vector<int> prediction(plane.truth.size(), -1);
  std::vector<double> expected(plane.truth.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    if (i % 4 == 3) continue;
    const Eigen::Vector3d target = position(plane.mesh, plane.truth[i][1]);
    prediction[i] = nearest_vertex(plane.mesh, target - Eigen::Vector3d(shifts[i % 4] * plane.sqrt_area(), 0, 0));
    expected[i] = (position(plane.mesh, prediction[i]) - target).norm() / plane.sqrt_area();
  }
  const PredictionEvaluationResult result = evaluate_predictions(plane.halfedge, plane.truth, prediction);
  REQUIRE(result.error.size() == plane.truth.size());
  CHECK(result.sqrt_area == Approx(plane.sqrt_area()).epsilon(1e-12));
  long none = 0;
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    INFO("pair " << i);
    if (i % 4 == 3) {
      CHECK(std::isinf(result.error[i]));
      ++none;
    } else {
      CHECK(result.error[i] == Approx(expected[i]).epsilon(1e-6).margin(1e-9));
    }
  }
  // Recall at 0.2 counts every pair with a prediction (all are within 0.164), none without.
  const double n = static_cast<double>(plane.truth.size());
  CHECK(result.recall.overall.pairs == static_cast<long>(plane.truth.size()));
  CHECK(result.recall.overall.fraction[2] == Approx((n - none) / n));
  CHECK(result.recall.overall.fraction[0] < result.recall.overall.fraction[1]);

  // Every pair twice: the same errors and the same number of solves (keys are deduplicated).
  std::vector<std::array<int, 2>> doubled = plane.truth;
  doubled.insert(doubled.end(), plane.truth.begin(), plane.truth.end());
  std::vector<int> doubled_prediction = prediction;
  doubled_prediction.insert(doubled_prediction.end(), prediction.begin(), prediction.end());
  const PredictionEvaluationResult twice = evaluate_predictions(plane.halfedge, doubled, doubled_prediction);
  CHECK(std::vector<double>(twice.error.begin(), twice.error.begin() + plane.truth.size()) == result.error);
  CHECK(std::vector<double>(twice.error.begin() + plane.truth.size(), twice.error.end()) == result.error);
  CHECK(twice.geodesic_solves == result.geodesic_solves);
  CHECK(result.geodesic_solves > 0);

  PredictionEvaluationResult serial;
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    serial = evaluate_predictions(plane.halfedge, plane.truth, prediction);
  }
  CHECK(serial.error == result.error);
  CHECK(serial.geodesic_solves == result.geodesic_solves);

  // The single prediction is the best-of-K error with K = 1.
  std::vector<std::vector<int>> images(plane.samples.size());
  std::vector<std::array<int, 2>> predicted;
  std::vector<int> predicted_vertex;
  for (std::size_t i = 0; i < plane.truth.size(); ++i)
    if (prediction[i] >= 0 && images[plane.truth[i][0]].empty()) {
      images[plane.truth[i][0]].push_back(prediction[i]);
      predicted.push_back(plane.truth[i]);
      predicted_vertex.push_back(prediction[i]);
    }
  CHECK(evaluate_symmetry(plane.halfedge, predicted, plane.samples, plane.slippability, images).error ==
        evaluate_predictions(plane.halfedge, predicted, predicted_vertex).error);

  CHECK_THROWS_AS(evaluate_predictions(plane.halfedge, plane.truth, {}), std::invalid_argument);
  std::vector<int> bad = prediction;
  bad[0] = plane.mesh.num_vertices();
  CHECK_THROWS_AS(evaluate_predictions(plane.halfedge, plane.truth, bad), std::invalid_argument);
}

TEST_CASE("capped pair distances: exact on the plane, +inf beyond the cap or without a vertex",
          "[symmetry_evaluation]") {
  MirroredPlane plane;
  const double cap = 0.5;
  std::vector<std::array<int, 2>> pairs = plane.truth;
  pairs.push_back({0, -1});
  const std::vector<double> distance = capped_pair_distances(plane.halfedge, pairs, cap);
  REQUIRE(distance.size() == pairs.size());
  long within = 0, beyond = 0;
  for (std::size_t i = 0; i < plane.truth.size(); ++i) {
    INFO("pair " << i);
    const auto [x, tx] = plane.truth[i];
    const double d = (position(plane.mesh, x) - position(plane.mesh, tx)).norm();
    if (d <= cap - 1e-9) {
      CHECK(distance[i] == Approx(d).epsilon(1e-6));
      ++within;
    } else if (d > cap + 1e-9) {
      CHECK(std::isinf(distance[i]));
      ++beyond;
    }
  }
  CHECK(within > 10);  // the truth pairs near the mirror line x = 1
  CHECK(beyond > 10);
  CHECK(std::isinf(distance.back()));
  CHECK_THROWS_AS(capped_pair_distances(plane.halfedge, {{0, -2}}, cap), std::invalid_argument);
}
