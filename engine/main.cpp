// The rsym command line: registers the subcommands (each in its own engine/*_command.h) and
// dispatches to the parsed one. Exit codes are in engine/exit_codes.h and the README.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/batch_command.h"
#include "engine/detect_command.h"
#include "engine/eval_command.h"
#include "engine/exit_codes.h"
#include "engine/merge_command.h"
#include "engine/render_command.h"
#include "engine/results_commands.h"
#include "kernels/shape_generators.h"

int main(int argc, char** argv) {
  CLI::App app{"rsym: partial intrinsic symmetries of surfaces (r-symmetries)"};
  app.set_version_flag("--version", std::string("rsym ") + RSYM_VERSION);
  app.require_subcommand(1);

  rsym::DetectCommand detect;
  rsym::add_detect_command(app, detect);
  rsym::BatchCommand batch;
  rsym::add_batch_command(app, batch);
  rsym::MergeCommand merge;
  rsym::add_merge_command(app, merge);
  rsym::EvalCommand eval;
  rsym::add_eval_command(app, eval);

  std::string results_path, field = "slippability", ply_path;
  double new_threshold = 0;
  CLI::App* reclassify = app.add_subcommand(
      "reclassify", "Relabel slippability from the stored eigenvalues with a new threshold");
  reclassify->add_option("results", results_path, "rsym results file (.h5)")->required();
  reclassify->add_option("--threshold", new_threshold, "threshold on the normalized eigenvalues")
      ->required()->check(CLI::Range(0.0, 1e6));

  CLI::App* export_ply = app.add_subcommand("export", "Write a PLY whose vertex colours show a field");
  export_ply->add_option("results", results_path, "rsym results file (.h5)")->required();
  int export_from = -1;
  export_ply->add_option("--field", field, "field to colour: slippability, or sfe (needs --from)")
      ->check(CLI::IsMember({"slippability", "sfe"}))
      ->capture_default_str();
  CLI::Option* from_option = export_ply->add_option(
      "--from", export_from, "sfe: the processed-mesh vertex (row of /mesh/vertices) distances are measured from");
  export_ply->add_option("-o,--output", ply_path, "output PLY")->required();
  export_ply->callback([&] {
    if (field == "sfe" && from_option->count() == 0) throw CLI::ValidationError("--from", "--field sfe needs --from VERTEX");
  });

  rsym::RenderCommandLine render_line;
  CLI::App* render = rsym::add_render_subcommand(app, render_line);

  CLI::App* shapes = app.add_subcommand("shapes", "List the built-in example shapes");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? rsym::kExitSuccess : rsym::kExitUsage;
  }

  if (reclassify->parsed()) return rsym::run_reclassify(results_path, new_threshold);
  if (export_ply->parsed()) return rsym::run_export(results_path, field, export_from, ply_path);
  if (render->parsed()) return rsym::run_render(render_line);
  if (shapes->parsed()) {
    for (const rsym::ShapeInfo& info : rsym::builtin_shapes())
      std::printf("builtin:%-22s %s\n", info.name.c_str(), info.description.c_str());
    return rsym::kExitSuccess;
  }

  const std::string command_line = rsym::joined_command_line(argc, argv);
  if (detect.command->parsed()) return rsym::run_detect_command(detect, command_line);
  if (batch.command->parsed()) return rsym::run_batch_command(batch, command_line);
  if (merge.command->parsed()) return rsym::run_merge_command(merge);
  if (eval.command->parsed()) return rsym::run_eval_command(eval);
  return rsym::kExitUsage;
}
