// Ground-truth evaluation of detected symmetries with the protocol of Kim, Lipman and
// Funkhouser (Blended Intrinsic Maps, 2011): for a ground-truth symmetric pair (x, T(x)), the
// error of a prediction y is the geodesic distance on the surface from T(x) to y, divided by
// sqrt(surface area); results are fractions of pairs whose error is below thresholds.
//
// rsym predicts images for samples, not vertices: x is represented by its nearest sample s
// (nearest_sample.h), and the predictions for x are the image samples given for s (rsym eval
// gives s's images under every mapped disk of /discrete/pairs that contains it, disk_images.h). A pair's error is the smallest
// error over those predictions ("T(x) is among x's reported images within the threshold"),
// +inf when s has none ("best of K", K the number of images of s). evaluate_predictions
// scores a single prediction per pair instead (a dense map's image of x), with the same
// geodesic solve.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "kernels/halfedge_mesh.h"

namespace rsym {

// Slippability classes 0..3 (slippage_analysis.h); pairs whose source has no sample carry
// this value and count only in the overall figures.
constexpr std::uint8_t kNoSlippability = 255;

struct SymmetryEvaluationOptions {
  // Error thresholds of the summary, as fractions of sqrt(area): Kim et al.'s 0.05 / 0.1 and
  // their "correct" threshold 0.2.
  std::vector<double> thresholds = {0.05, 0.1, 0.2};
  // The recall curve: curve_points thresholds evenly spaced on [0, curve_max].
  double curve_max = 0.25;
  int curve_points = 51;  // step 0.005
};

// Fractions of pairs with error <= each threshold, over one group of pairs (a class, a shape,
// a whole set). With no pairs every fraction is NaN (undefined, not 0).
struct RecallSummary {
  long pairs = 0;
  std::vector<double> fraction;        // one per SymmetryEvaluationOptions::thresholds
  std::vector<double> curve_fraction;  // one per curve threshold
};

struct SymmetryRecall {
  std::vector<double> thresholds;        // copied from the options
  std::vector<double> curve_thresholds;  // the curve grid, 0 .. curve_max
  RecallSummary overall;
  std::array<RecallSummary, 4> by_slippability;  // pairs whose source sample is t-slippable
};

struct SymmetryEvaluationResult {
  double sqrt_area = 0;  // the unit of every error
  // Largest error measured: max(thresholds, curve_max). Geodesics are only propagated this
  // far from T(x), so an error above it is reported as +inf ("no image within reach").
  double max_error = 0;
  // Per ground-truth pair, in input order:
  std::vector<double> error;                // min geodesic distance / sqrt(area), or +inf
  std::vector<int> source_sample;           // sample nearest x, -1 if x's component has none
  std::vector<std::uint8_t> slippability;   // of source_sample, kNoSlippability if none
  SymmetryRecall recall;
  long geodesic_solves = 0;  // single-source solves run (for the time report)
};

// Evaluates reported images against ground-truth pairs.
//   mesh:          the processed mesh the samples live on (its total area gives sqrt(area)).
//   truth_pairs:   P pairs (x, T(x)) of processed vertex indices; x == T(x) is allowed (a
//                  fixed point: its error is the distance from x to the nearest prediction).
//   sample_vertex: S, the processed vertex of each sample.
//   slippability:  S, slippability class 0..3 of each sample.
//   sample_images: S lists of image sample indices reported for each sample (any order,
//                  duplicates harmless).
// Work: errors depend only on (T(x), source sample), so each distinct such key is computed
// once, however many pairs share it (tosca's 5,000 truth lines map several to one vertex).
// A key costs at most one or two single-source geodesic solves from T(x): the Euclidean
// distance to the nearest prediction bounds the geodesic one from below, so a key whose
// nearest prediction is farther than max_error in space is +inf without a solve, and the
// first solve only reaches 1.5 times that bound (a correct prediction is found cheaply); the
// second, if needed, reaches max_error. Keys run in parallel (oneTBB), each independently,
// so the result is identical for any thread count.
// Throws std::invalid_argument on sizes or indices out of range.
SymmetryEvaluationResult evaluate_symmetry(const HalfedgeMesh& mesh,
                                           const std::vector<std::array<int, 2>>& truth_pairs,
                                           const std::vector<int>& sample_vertex,
                                           const std::vector<std::uint8_t>& slippability,
                                           const std::vector<std::vector<int>>& sample_images,
                                           const SymmetryEvaluationOptions& options = {});

// One prediction per ground-truth pair (a dense map's image of x): its error and recall.
struct PredictionEvaluationResult {
  double sqrt_area = 0;
  double max_error = 0;       // as SymmetryEvaluationResult::max_error
  std::vector<double> error;  // per pair: geodesic distance / sqrt(area), +inf (no prediction, out of reach)
  SymmetryRecall recall;      // overall only (the by_slippability groups hold no pairs)
  long geodesic_solves = 0;
};

// Evaluates one prediction vertex per ground-truth pair.
//   mesh:        the processed mesh (its total area gives sqrt(area)).
//   truth_pairs: P pairs (x, T(x)) of processed vertex indices.
//   prediction:  P processed vertices, the prediction for each pair; -1 = none (error +inf).
// The error is the geodesic distance from T(x) to the prediction / sqrt(area), measured up
// to max_error as in evaluate_symmetry (same two-step solve); identical (T(x), prediction)
// keys are solved once, in parallel, so the result is identical for any thread count.
// Throws std::invalid_argument on sizes or indices out of range.
PredictionEvaluationResult evaluate_predictions(const HalfedgeMesh& mesh,
                                                const std::vector<std::array<int, 2>>& truth_pairs,
                                                const std::vector<int>& prediction,
                                                const SymmetryEvaluationOptions& options = {});

// Geodesic distance (mesh units) between the two vertices of each pair, solved from the
// first, +inf when it exceeds max_distance or either vertex is -1. Identical pairs are solved
// once, in parallel; the result does not depend on the thread count. `solves`, if given,
// receives the number of single-source solves run.
// Throws std::invalid_argument on vertices out of range [-1, V).
std::vector<double> capped_pair_distances(const HalfedgeMesh& mesh, const std::vector<std::array<int, 2>>& pairs,
                                          double max_distance, long* solves = nullptr);

// The recall figures of any collection of pairs (one shape, or a whole set pooled):
// error[i] and slippability[i] per pair, as in SymmetryEvaluationResult.
SymmetryRecall summarize_recall(const std::vector<double>& error,
                                const std::vector<std::uint8_t>& slippability,
                                const SymmetryEvaluationOptions& options = {});

}  // namespace rsym
