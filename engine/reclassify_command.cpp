#include "engine/reclassify_command.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "engine/cli_checks.h"
#include "engine/command_errors.h"
#include "engine/exit_codes.h"
#include "io/result_file.h"
#include "io/result_reader.h"
#include "kernels/slippage_analysis.h"

namespace rsym {
namespace {

void print_histogram(const std::vector<std::uint8_t>& classes, double threshold) {
  std::array<long, 4> count{};
  for (std::uint8_t t : classes) ++count[std::min<int>(t, 3)];
  std::printf("threshold %.6g: 0-slippable %ld, 1-slippable %ld, 2-slippable %ld, 3-slippable %ld (of %zu samples)\n",
              threshold, count[0], count[1], count[2], count[3], classes.size());
}

}  // namespace

void add_reclassify_command(CLI::App& app, ReclassifyCommand& reclassify) {
  CLI::App* command = app.add_subcommand(
      "reclassify", "Relabel slippability from the stored eigenvalues with a new threshold");
  command->add_option("results", reclassify.results_path, "rsym results file (.h5)")->required();
  command->add_option("--threshold", reclassify.threshold, "threshold on the normalized eigenvalues")
      ->required()->check(finite_range(0.0, 1e6));
  reclassify.command = command;
}

int run_reclassify_command(const ReclassifyCommand& reclassify) {
  return run_reporting_errors([&] {
    std::vector<std::uint8_t> classes;
    {
      // Closed before the file is opened for editing.
      const ResultFileReader file(reclassify.results_path);
      classes = classify_slippability(file.slippage().eigenvalues, reclassify.threshold);
    }
    ResultFileUpdater edit(reclassify.results_path);
    edit.write_slippability(classes, reclassify.threshold, "rsym reclassify --threshold");
    edit.close();
    print_histogram(classes, reclassify.threshold);
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace rsym
