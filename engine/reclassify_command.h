// `rsym reclassify IN.h5 --threshold X (-o OUT.h5 | --in-place)`: the paper's interactive
// slippage threshold (Section 5.1). Relabels every sample from the stored eigenvalues with the
// new threshold (no recomputation). The input is copied to a temporary (io/output_file.h), the
// classes and threshold attributes are replaced there, and the copy is renamed to OUT.h5 (or
// over IN.h5 with --in-place), so an interruption at any point leaves IN.h5 as it was and never
// a file without classes. /discrete is not recomputed: when it exists, the threshold it was made
// at (the detect run's, from the `parameters` attribute) is kept as /discrete/slippage_threshold
// and a one-line note says so.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rsym {

struct ReclassifyCommand {
  std::string results_path;  // rsym results file (.h5) read
  std::string output_path;   // -o: the relabelled copy ("" with --in-place)
  bool in_place = false;     // --in-place: the copy replaces results_path
  double threshold = 0;      // on the normalized eigenvalues
  int scale = 0;             // --scale: the scale relabelled in a file of several
  CLI::App* command = nullptr;
};

// Registers the `reclassify` subcommand on `app`, bound to `reclassify` (which must outlive parsing).
void add_reclassify_command(CLI::App& app, ReclassifyCommand& reclassify);

// Runs a parsed reclassify command and prints the class histogram. Returns an exit code
// (engine/exit_codes.h); errors go to stderr as one line.
int run_reclassify_command(const ReclassifyCommand& reclassify);

}  // namespace rsym
