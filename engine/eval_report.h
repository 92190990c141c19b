// The report of `rsym eval` (docs/EVAL.md): per-shape evaluations pooled per set, written as
// Markdown, CSV and PNG charts.
#pragma once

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
  long fixed_points = 0;    // truth entries with T(x) = x, left out
  long truth_pairs_total = 0;  // pairs in the truth files; recall.overall.pairs of them evaluated
  std::array<long, 4> sample_classes{};  // samples per slippability class
  std::vector<double> error;             // per truth pair (SymmetryEvaluationResult::error)
  std::vector<std::uint8_t> slippability;  // per truth pair, of its source sample
  SymmetryRecall recall;
  // One per timing_stage_names() entry; empty when the file has no such attribute.
  std::vector<std::optional<double>> stage_seconds;
  double eval_seconds = 0;  // wall time of this evaluation (reading, truth, kernel)

  bool evaluated() const { return status == "ok" || status == "no discrete output"; }
};

struct EvalReportContext {
  std::string results_dir, manifest_path, data_root;
  long max_pairs = 0;  // --max-pairs (0: every pair)
  SymmetryEvaluationOptions options;
};

// Writes report.md, report.csv, curves.png, curves_nonslippable.png and slippability.png
// into report_dir (created if needed), each atomically (tmp + rename). Sets appear in order
// of first appearance in `shapes`; set figures pool the pairs of the set's evaluated shapes.
// Throws OutputException.
void write_eval_report(const std::string& report_dir, const std::vector<ShapeEvaluation>& shapes,
                       const EvalReportContext& context);

}  // namespace rsym
