// The rsym command line: registers the subcommands (each in its own engine/*_command.h) and
// dispatches to the parsed one. Exit codes are in engine/exit_codes.h and the README.
#include <string>

#include <CLI/CLI.hpp>

#include "engine/batch_command.h"
#include "engine/detect_command.h"
#include "engine/eval_command.h"
#include "engine/exit_codes.h"
#include "engine/export_command.h"
#include "engine/merge_command.h"
#include "engine/reclassify_command.h"
#include "engine/render_command.h"
#include "engine/shapes_command.h"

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
  rsym::ReclassifyCommand reclassify;
  rsym::add_reclassify_command(app, reclassify);
  rsym::ExportCommand export_command;
  rsym::add_export_command(app, export_command);
  rsym::RenderCommandLine render_line;
  CLI::App* render = rsym::add_render_subcommand(app, render_line);
  rsym::ShapesCommand shapes;
  rsym::add_shapes_command(app, shapes);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? rsym::kExitSuccess : rsym::kExitUsage;
  }

  if (reclassify.command->parsed()) return rsym::run_reclassify_command(reclassify);
  if (export_command.command->parsed()) return rsym::run_export_command(export_command);
  if (render->parsed()) return rsym::run_render(render_line);
  if (shapes.command->parsed()) return rsym::run_shapes_command(shapes);

  const std::string command_line = rsym::joined_command_line(argc, argv);
  if (detect.command->parsed()) return rsym::run_detect_command(detect, command_line);
  if (batch.command->parsed()) return rsym::run_batch_command(batch, command_line);
  if (merge.command->parsed()) return rsym::run_merge_command(merge);
  if (eval.command->parsed()) return rsym::run_eval_command(eval);
  return rsym::kExitUsage;
}
