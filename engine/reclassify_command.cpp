#include "engine/reclassify_command.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "engine/cli_checks.h"
#include "engine/cli_help.h"
#include "engine/command_errors.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "engine/vertex_fields.h"
#include "io/output_file.h"
#include "io/result_file.h"
#include "io/result_reader.h"
#include "kernels/errors.h"
#include "kernels/slippage_analysis.h"

namespace rsym {
namespace {

void print_histogram(const std::vector<std::uint8_t>& classes, double threshold) {
  std::array<long, 4> count{};
  for (std::uint8_t t : classes) ++count[std::min<int>(t, 3)];
  std::printf("threshold %.6g: 0-slippable %ld, 1-slippable %ld, 2-slippable %ld, 3-slippable %ld (of %zu samples)\n",
              threshold, count[0], count[1], count[2], count[3], classes.size());
}

// The slippage threshold /discrete was made at: a previous reclassify's record, else the one
// the detect run classified with (/slippage's threshold attribute, the value in force);
// nullopt when neither is stored.
std::optional<double> discrete_threshold(const ResultFileReader& file) {
  if (std::optional<double> recorded = file.discrete_threshold()) return recorded;
  return file.slippage().threshold;
}

}  // namespace

void add_reclassify_command(CLI::App& app, ReclassifyCommand& reclassify) {
  CLI::App* command = app.add_subcommand(
      "reclassify", "Relabel slippability from the stored eigenvalues with a new threshold (into a copy)");
  command->add_option("results", reclassify.results_path, "rsym results file (.h5)")->required();
  command->add_option("--threshold", reclassify.threshold, "threshold on the normalized eigenvalues")
      ->required()->check(finite_range(0.0, 1e6));
  add_scale_option(*command, reclassify.scale);
  CLI::Option* output = command->add_option("-o,--output", reclassify.output_path,
                                            "relabelled copy (written as OUT.tmp.<pid>.<random>, then renamed)");
  CLI::Option* in_place = command->add_flag(
      "--in-place", reclassify.in_place, "replace RESULTS itself (by a complete copy renamed over it)");
  output->excludes(in_place);
  command->callback([output, in_place] {
    if (output->count() == 0 && in_place->count() == 0)
      throw CLI::ValidationError("-o", "give -o OUT.h5 for a relabelled copy, or --in-place");
  });
  set_help_examples(*command,
                    {{"rsym reclassify cat0.h5 --threshold 1e-2 -o cat0-t.h5", "a relabelled copy"},
                     {"rsym reclassify cat0.h5 --threshold 1e-2 --in-place", "relabel the file itself"}},
                    "The discrete results stay those of the threshold they were found at; the copy says so.");
  reclassify.command = command;
}

int run_reclassify_command(const ReclassifyCommand& reclassify) {
  const std::string& input = reclassify.results_path;
  const std::string& output = reclassify.in_place ? input : reclassify.output_path;
  install_exit_on_interrupt(output);
  return run_reporting_errors([&] {
    if (!reclassify.in_place) check_output_is_not_input(output, {input});
    std::vector<std::uint8_t> classes;
    std::optional<double> discrete_at;
    {
      const ResultFileReader file(input, reclassify.scale);
      file.validate();  // the copy carries every group on
      classes = classify_slippability(file.slippage().eigenvalues, reclassify.threshold);
      if (file.has_discrete()) discrete_at = discrete_threshold(file);
    }
    TemporaryOutput copy(output);
    std::error_code error;
    std::filesystem::copy_file(input, copy.path(), std::filesystem::copy_options::overwrite_existing, error);
    if (error) throw OutputException(output + ": cannot copy " + input + " to " + copy.path() + " (" + error.message() + ")");
    {
      ResultFileUpdater edit(copy.path(), reclassify.scale);
      edit.write_slippability(classes, reclassify.threshold, "rsym reclassify --threshold");
      if (discrete_at) edit.write_discrete_threshold(*discrete_at);
      edit.close();
    }
    copy.commit();
    print_histogram(classes, reclassify.threshold);
    if (discrete_at && *discrete_at != reclassify.threshold)
      std::printf("note: %s: /discrete was made at slippage threshold %.6g and is not recomputed\n", output.c_str(),
                  *discrete_at);
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace rsym
