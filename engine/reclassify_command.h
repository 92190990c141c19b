// `rsym reclassify OUT.h5 --threshold X`: the paper's interactive slippage threshold (Section
// 5.1). Relabels every sample from the stored eigenvalues with the new threshold (no
// recomputation), rewriting the slippability classes and the threshold attributes in place.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rsym {

struct ReclassifyCommand {
  std::string results_path;  // rsym results file (.h5), edited in place
  double threshold = 0;      // on the normalized eigenvalues
  CLI::App* command = nullptr;
};

// Registers the `reclassify` subcommand on `app`, bound to `reclassify` (which must outlive parsing).
void add_reclassify_command(CLI::App& app, ReclassifyCommand& reclassify);

// Runs a parsed reclassify command and prints the class histogram. Returns an exit code
// (engine/exit_codes.h); errors go to stderr as one line.
int run_reclassify_command(const ReclassifyCommand& reclassify);

}  // namespace rsym
