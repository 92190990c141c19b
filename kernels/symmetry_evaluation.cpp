#include "kernels/symmetry_evaluation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "kernels/local_geodesics.h"
#include "kernels/nearest_sample.h"

namespace rsym {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Smallest geodesic distance from the solver's source to any of `targets`, if it is at most
// `radius` (the solver reached every vertex that close), else +inf.
double nearest_reached(const LocalGeodesicSolver& solver, const std::vector<int>& targets, double radius) {
  double best = kInfinity;
  for (int v : targets) best = std::min(best, solver.distance(v));
  return best <= radius ? best : kInfinity;
}

// Geodesic distance (mesh units) from vertex `from` to the nearest of `targets`, or +inf if
// it exceeds max_distance. See the header for the two-step radius.
double distance_to_nearest(LocalGeodesicSolver& solver, int from, const std::vector<int>& targets,
                           double max_distance, int& solves) {
  if (targets.empty()) return kInfinity;
  const HalfedgeMesh& mesh = solver.mesh();
  const Eigen::Vector3d p = mesh.position(from);
  double lower_bound = kInfinity;
  for (int v : targets) lower_bound = std::min(lower_bound, (mesh.position(v) - p).norm());
  if (lower_bound > max_distance) return kInfinity;
  // Near a correct prediction the surface is nearly flat and the geodesic barely longer than
  // the chord: 1.5 times the chord plus two edge lengths finds it in the first solve, whose
  // cost grows with the square of its radius; a geodesic longer than that (around a fold,
  // across a gap between limbs) takes the second solve.
  const double first_radius = std::min(max_distance, 1.5 * lower_bound + 2 * mesh.mean_edge_length());
  solver.solve(from, first_radius);
  ++solves;
  const double found = nearest_reached(solver, targets, first_radius);
  if (found < kInfinity || first_radius >= max_distance) return found;
  solver.solve(from, max_distance);
  ++solves;
  return nearest_reached(solver, targets, max_distance);
}

// For each key (from, t): the geodesic distance from vertex `from` to the nearest of
// targets_of(t) (a const std::vector<int>&), +inf beyond max_distance or when from or t is -1.
// Keys run in parallel (oneTBB), each independently of the others and of the thread count.
template <class TargetsOf>
std::vector<double> nearest_distances(const HalfedgeMesh& mesh, const std::vector<std::pair<int, int>>& keys,
                                      TargetsOf targets_of, double max_distance, long& solves) {
  std::vector<double> distance(keys.size(), kInfinity);
  std::vector<int> key_solves(keys.size(), 0);
  tbb::enumerable_thread_specific<LocalGeodesicSolver> solvers([&] { return LocalGeodesicSolver(mesh); });
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, keys.size(), 16), [&](const auto& range) {
    LocalGeodesicSolver& solver = solvers.local();
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const auto [from, target] = keys[k];
      if (from < 0 || target < 0) continue;
      distance[k] = distance_to_nearest(solver, from, targets_of(target), max_distance, key_solves[k]);
    }
  });
  for (int n : key_solves) solves += n;
  return distance;
}

// The distinct keys, sorted, and the index of each key among them.
std::vector<std::pair<int, int>> distinct_keys(const std::vector<std::pair<int, int>>& keys,
                                               std::vector<std::size_t>& index) {
  std::vector<std::pair<int, int>> distinct = keys;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  index.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i)
    index[i] = static_cast<std::size_t>(std::lower_bound(distinct.begin(), distinct.end(), keys[i]) - distinct.begin());
  return distinct;
}

double max_error_of(const SymmetryEvaluationOptions& options) {
  double max_error = options.curve_max;
  for (double t : options.thresholds) max_error = std::max(max_error, t);
  return max_error;
}

RecallSummary summarize_group(const std::vector<double>& sorted_errors, const std::vector<double>& thresholds,
                              const std::vector<double>& curve_thresholds) {
  RecallSummary summary;
  summary.pairs = static_cast<long>(sorted_errors.size());
  const auto fraction_within = [&](double threshold) {
    if (sorted_errors.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto end = std::upper_bound(sorted_errors.begin(), sorted_errors.end(), threshold);
    return double(end - sorted_errors.begin()) / double(sorted_errors.size());
  };
  for (double t : thresholds) summary.fraction.push_back(fraction_within(t));
  for (double t : curve_thresholds) summary.curve_fraction.push_back(fraction_within(t));
  return summary;
}

}  // namespace

SymmetryRecall summarize_recall(const std::vector<double>& error, const std::vector<std::uint8_t>& slippability,
                                const SymmetryEvaluationOptions& options) {
  if (error.size() != slippability.size())
    throw std::invalid_argument("summarize_recall: error and slippability differ in size");
  if (options.curve_points < 2 || !(options.curve_max > 0))
    throw std::invalid_argument("summarize_recall: the curve needs >= 2 points and curve_max > 0");
  SymmetryRecall recall;
  recall.thresholds = options.thresholds;
  for (int i = 0; i < options.curve_points; ++i)
    recall.curve_thresholds.push_back(options.curve_max * i / (options.curve_points - 1));

  std::vector<double> all = error;
  std::array<std::vector<double>, 4> by_class;
  for (std::size_t i = 0; i < error.size(); ++i)
    if (slippability[i] < 4) by_class[slippability[i]].push_back(error[i]);
  std::sort(all.begin(), all.end());
  recall.overall = summarize_group(all, recall.thresholds, recall.curve_thresholds);
  for (int t = 0; t < 4; ++t) {
    std::sort(by_class[t].begin(), by_class[t].end());
    recall.by_slippability[t] = summarize_group(by_class[t], recall.thresholds, recall.curve_thresholds);
  }
  return recall;
}

SymmetryEvaluationResult evaluate_symmetry(const HalfedgeMesh& mesh,
                                           const std::vector<std::array<int, 2>>& truth_pairs,
                                           const std::vector<int>& sample_vertex,
                                           const std::vector<std::uint8_t>& slippability,
                                           const std::vector<std::vector<int>>& sample_images,
                                           const SymmetryEvaluationOptions& options) {
  const int num_vertices = mesh.num_vertices();
  const int num_samples = static_cast<int>(sample_vertex.size());
  if (slippability.size() != sample_vertex.size() || sample_images.size() != sample_vertex.size())
    throw std::invalid_argument("evaluate_symmetry: sample_vertex, slippability and sample_images differ in size");
  for (int v : sample_vertex)
    if (v < 0 || v >= num_vertices) throw std::invalid_argument("evaluate_symmetry: sample vertex out of range");
  for (const std::vector<int>& images : sample_images)
    for (int k : images)
      if (k < 0 || k >= num_samples) throw std::invalid_argument("evaluate_symmetry: image sample out of range");
  for (const std::array<int, 2>& pair : truth_pairs)
    if (pair[0] < 0 || pair[0] >= num_vertices || pair[1] < 0 || pair[1] >= num_vertices)
      throw std::invalid_argument("evaluate_symmetry: truth pair vertex out of range");

  SymmetryEvaluationResult result;
  result.sqrt_area = std::sqrt(mesh.total_area());
  result.max_error = max_error_of(options);

  const std::vector<int> nearest = nearest_sample_of_vertex(mesh, sample_vertex);
  const std::size_t num_pairs = truth_pairs.size();
  result.source_sample.resize(num_pairs);
  result.slippability.resize(num_pairs);
  // Each pair's (T(x), source sample) key; errors are computed per distinct key.
  std::vector<std::pair<int, int>> keys(num_pairs);
  for (std::size_t i = 0; i < num_pairs; ++i) {
    const int s = nearest[truth_pairs[i][0]];
    result.source_sample[i] = s;
    result.slippability[i] = s < 0 ? kNoSlippability : slippability[s];
    keys[i] = {truth_pairs[i][1], s};
  }
  std::vector<std::size_t> key_index;
  const std::vector<std::pair<int, int>> distinct = distinct_keys(keys, key_index);

  // Prediction vertices of each sample, sorted and unique.
  std::vector<std::vector<int>> image_vertices(num_samples);
  for (int s = 0; s < num_samples; ++s) {
    for (int k : sample_images[s]) image_vertices[s].push_back(sample_vertex[k]);
    std::sort(image_vertices[s].begin(), image_vertices[s].end());
    image_vertices[s].erase(std::unique(image_vertices[s].begin(), image_vertices[s].end()),
                            image_vertices[s].end());
  }

  const double max_distance = result.max_error * result.sqrt_area;
  const std::vector<double> key_distance = nearest_distances(
      mesh, distinct, [&](int sample) -> const std::vector<int>& { return image_vertices[sample]; }, max_distance,
      result.geodesic_solves);
  result.error.resize(num_pairs);
  for (std::size_t i = 0; i < num_pairs; ++i) result.error[i] = key_distance[key_index[i]] / result.sqrt_area;
  result.recall = summarize_recall(result.error, result.slippability, options);
  return result;
}

std::vector<double> capped_pair_distances(const HalfedgeMesh& mesh, const std::vector<std::array<int, 2>>& pairs,
                                          double max_distance, long* solves) {
  const int num_vertices = mesh.num_vertices();
  std::vector<std::pair<int, int>> keys(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    for (int v : pairs[i])
      if (v < -1 || v >= num_vertices) throw std::invalid_argument("capped_pair_distances: vertex out of range");
    keys[i] = {pairs[i][0], pairs[i][1]};
  }
  std::vector<std::size_t> key_index;
  const std::vector<std::pair<int, int>> distinct = distinct_keys(keys, key_index);
  // distance_to_nearest takes a target list: one single-vertex list per distinct target.
  std::vector<std::vector<int>> single(num_vertices);
  for (const auto& key : distinct)
    if (key.second >= 0 && single[key.second].empty()) single[key.second].push_back(key.second);
  long run = 0;
  const std::vector<double> key_distance = nearest_distances(
      mesh, distinct, [&](int v) -> const std::vector<int>& { return single[v]; }, max_distance, run);
  if (solves) *solves = run;
  std::vector<double> distance(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) distance[i] = key_distance[key_index[i]];
  return distance;
}

PredictionEvaluationResult evaluate_predictions(const HalfedgeMesh& mesh,
                                                const std::vector<std::array<int, 2>>& truth_pairs,
                                                const std::vector<int>& prediction,
                                                const SymmetryEvaluationOptions& options) {
  const int num_vertices = mesh.num_vertices();
  if (prediction.size() != truth_pairs.size())
    throw std::invalid_argument("evaluate_predictions: truth_pairs and prediction differ in size");
  std::vector<std::array<int, 2>> keys(truth_pairs.size());
  for (std::size_t i = 0; i < truth_pairs.size(); ++i) {
    const std::array<int, 2>& pair = truth_pairs[i];
    if (pair[0] < 0 || pair[0] >= num_vertices || pair[1] < 0 || pair[1] >= num_vertices)
      throw std::invalid_argument("evaluate_predictions: truth pair vertex out of range");
    if (prediction[i] < -1 || prediction[i] >= num_vertices)
      throw std::invalid_argument("evaluate_predictions: prediction vertex out of range");
    keys[i] = {pair[1], prediction[i]};  // solved from T(x), as evaluate_symmetry
  }
  PredictionEvaluationResult result;
  result.sqrt_area = std::sqrt(mesh.total_area());
  result.max_error = max_error_of(options);
  result.error = capped_pair_distances(mesh, keys, result.max_error * result.sqrt_area, &result.geodesic_solves);
  for (double& e : result.error) e /= result.sqrt_area;
  result.recall = summarize_recall(result.error, std::vector<std::uint8_t>(result.error.size(), kNoSlippability), options);
  return result;
}

}  // namespace rsym
