// `rsym eval RESULTS/ datasets.txt`: ground-truth evaluation of a batch run with the protocol
// of Kim et al. (kernels/symmetry_evaluation.h): per shape and per set, the fraction of
// ground-truth symmetric pairs (x, T(x)) farther apart than --min-pair-distance-factor r whose
// true image is recovered within 0.05, 0.1 and 0.2 sqrt(area), (a) by the dense map (the single
// image of x under symmetry map 0, /discrete/symmetry_maps) and (b) among all K images reported
// for x's sample ("best of K", split by the slippability of the source sample); coverage, the
// dense map's precision, slippability histograms, time per stage. Report files, columns and
// exit codes: docs/EVAL.md.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rsym {

struct EvalCommand {
  std::string results_dir;    // RESULTS/ of rsym batch: RESULTS/<set>/<shape>.h5
  std::string manifest_path;  // datasets.txt (truth formats and files)
  std::string data_root;      // empty: default_data_root(manifest_path)
  std::string report_dir;     // empty: RESULTS/eval
  std::string only;           // glob (fnmatch) on "set/shape"; empty: every shape
  // At most this many ground-truth pairs per shape, evenly spread over the truth file's order
  // (0 = all). KIDS has 59,262 pairs on a 60k-vertex mesh, several minutes of geodesics;
  // 10,000 pairs estimate its recall within about 0.5 %.
  long max_pairs = 10000;
  // Truth pairs whose geodesic distance d(x, T(x)) on the processed mesh is at most this many
  // times the file's radius r are left out (counted as near pairs): within the r-disk the
  // pair is barely a symmetry. 0 keeps every pair.
  double min_pair_distance_factor = 2;
  // Results files of several scales (rsym batch --radius-fraction 0.1,0.2,0.3): -1 evaluates
  // every scale, each into REPORT_DIR/r<fraction>/; K >= 0 only scale K, into REPORT_DIR.
  int scale = -1;
  int threads = 0;            // worker threads for the geodesics (0 = all cores)
  bool quiet = false;         // no per-shape lines (errors still printed)
  CLI::App* command = nullptr;
};

// Registers the `eval` subcommand on `app`, bound to `eval` (which must outlive parsing).
void add_eval_command(CLI::App& app, EvalCommand& eval);

// Runs a parsed eval command and writes REPORT_DIR/{report.md, report.csv, curves.png,
// curves_nonslippable.png, slippability.png}. Returns an exit code (engine/exit_codes.h):
// 0 report written (shapes without a results file are listed as missing, not an error),
// 3 unusable manifest, truth file or results file, or RESULTS/ missing (one-line message
// naming the file, nothing written), 4 report not writable.
int run_eval_command(const EvalCommand& eval);

}  // namespace rsym
