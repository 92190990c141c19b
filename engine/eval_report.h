// The report of `rsym eval` (docs/EVAL.md): per-shape evaluations pooled per set, written as
// Markdown, CSV and PNG charts.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kernels/symmetry_evaluation.h"

namespace rsym {

// The stages whose times a results file may carry as /timing attributes `<stage>_seconds`,
// in pipeline order.
const std::vector<std::string>& timing_stage_names();

struct ShapeEvaluation {
  std::string set, shape;
  // "ok"; "no discrete output" (the file has no /discrete: every pair counts as not
  // recovered); "missing" (no results file); "no ground truth" (the manifest says "-").
  // Only the first two are evaluated.
  std::string status;
  std::string note;  // why a shape is missing (its batch record), or empty
  long vertices = 0;        // processed mesh
  long samples = 0;
  long discrete_pairs = 0;  // rows of /discrete/pairs
  long symmetry_maps = 0;   // rows of /discrete/symmetry_maps (0 in files without them)
  long fixed_points = 0;    // truth entries with T(x) = x, left out
  long truth_pairs_total = 0;  // pairs in the truth files; recall.overall.pairs of them evaluated
  long near_pairs = 0;      // sampled pairs left out: d(x, T(x)) <= min_pair_distance_factor r
  std::array<long, 4> sample_classes{};  // samples per slippability class
  // Per evaluated truth pair:
  std::vector<double> error;               // best of K (SymmetryEvaluationResult::error)
  std::vector<std::uint8_t> slippability;  // of its source sample
  std::vector<int> image_count;            // K: distinct images of its source sample (mapped disks)
  std::vector<double> dense_error;         // the dense map's (PredictionEvaluationResult::error)
  std::vector<char> has_dense_image;       // x has an image under symmetry map 0
  std::vector<double> maps_error;          // the nearest image of x under the G symmetry maps
  std::vector<int> map_image_count;        // of the G symmetry maps, those that give x an image
  std::vector<char> several_images;        // the truth gives x images more than 2 r apart (rotations)
  // Where x has several true images and rsym reports some: the distinct places among the images
  // it chooses from (its sample's and the maps'; images within 2 r of a place's first are that
  // place), and the share of them holding an image within the last threshold of one of x's true
  // images, the precision of the best of K; 0 and NaN elsewhere.
  std::vector<int> several_image_places;
  std::vector<double> several_image_precision;
  SymmetryRecall recall;                   // best of K
  SymmetryRecall dense_recall;             // dense map (overall only)
  SymmetryRecall maps_recall;              // best of the symmetry maps (overall only)
  SymmetryRecall headline_recall;          // headline_error() (overall only)
  // One per timing_stage_names() entry; empty when the file has no such attribute.
  std::vector<std::optional<double>> stage_seconds;
  double eval_seconds = 0;  // wall time of this evaluation (reading, truth, kernel)

  bool evaluated() const { return status == "ok" || status == "no discrete output"; }
  // The headline error per pair: the dense map's where the truth gives x one image; where it
  // gives several, the best of every image rsym reports for x, its sample's K images (under the
  // mapped disks containing it) and its images under the symmetry maps (one map holds one
  // rotation; docs/EVAL.md).
  std::vector<double> headline_error() const {
    std::vector<double> headline = dense_error;
    for (std::size_t i = 0; i < headline.size(); ++i)
      if (several_images[i]) headline[i] = std::min(error[i], maps_error[i]);
    return headline;
  }
  // The number of images the headline chooses from for pair i where x has several true images.
  int headline_k(std::size_t i) const { return image_count[i] + map_image_count[i]; }
};

struct EvalReportContext {
  std::string results_dir, manifest_path, data_root;
  long max_pairs = 0;  // --max-pairs (0: every pair)
  double min_pair_distance_factor = 0;  // --min-pair-distance-factor (0: every pair)
  SymmetryEvaluationOptions options;
};

// Coverage figures of a group of evaluated pairs (one shape, or a set pooled); NaN when
// undefined (no pairs, or no pair with a dense image for the precision).
struct CoverageFigures {
  double dense_coverage = 0;            // fraction of pairs whose x has a dense-map image
  std::vector<double> dense_precision;  // per threshold: among those, the fraction within it
  double pair_coverage = 0;             // fraction of pairs whose source sample has an image
  double median_k = 0;                  // median K over the pairs with K >= 1
};
// Per pair: dense_error, has_dense_image, image_count (equal sizes) as in ShapeEvaluation.
CoverageFigures coverage_figures(const std::vector<double>& dense_error, const std::vector<char>& has_dense_image,
                                 const std::vector<int>& image_count, const std::vector<double>& thresholds);

// The per-shape console line of `rsym eval` (pairs, near pairs, dense and best-of-K recall at
// the last threshold with coverage and median K, the non-slippable figure, time).
std::string shape_console_summary(const ShapeEvaluation& shape);

// Writes report.md, report.csv, curves.png, curves_nonslippable.png and slippability.png
// into report_dir (created if needed), each atomically (tmp + rename). Sets appear in order
// of first appearance in `shapes`; set figures pool the pairs of the set's evaluated shapes.
// Throws OutputException.
void write_eval_report(const std::string& report_dir, const std::vector<ShapeEvaluation>& shapes,
                       const EvalReportContext& context);

}  // namespace rsym
