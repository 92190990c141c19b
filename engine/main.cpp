// The rsym command line: registers the subcommands (each in its own engine/*_command.h) and
// dispatches to the parsed one. Exit codes are in engine/exit_codes.h and the README.
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/batch_command.h"
#include "engine/cli_errors.h"
#include "engine/cli_help.h"
#include "engine/detect_command.h"
#include "engine/eval_command.h"
#include "engine/exit_codes.h"
#include "engine/export_command.h"
#include "engine/merge_command.h"
#include "engine/reclassify_command.h"
#include "engine/render_command.h"
#include "engine/shapes_command.h"
#include "engine/view_command.h"

namespace {

// One subcommand: its CLI11 app and what runs it once it is the parsed one.
struct Subcommand {
  CLI::App* command;
  std::function<int()> run;
};

// Registers `object` on `app` with `add` (one of the add_*_command functions) and returns the
// subcommand's app, which `add` stores in `object.command`.
template <class Object, class Add>
CLI::App* registered(CLI::App& app, Object& object, Add add) {
  add(app, object);
  return object.command;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rsym;
  CLI::App app{"rsym: partial intrinsic symmetries of surfaces (r-symmetries)"};
  app.set_version_flag("--version", std::string("rsym ") + RSYM_VERSION);
  app.require_subcommand(1);

  DetectCommand detect;
  BatchCommand batch;
  MergeCommand merge;
  EvalCommand eval;
  ReclassifyCommand reclassify;
  ExportCommand export_command;
  RenderCommandLine render_line;
  ShapesCommand shapes;
  ViewCommand view;
  const auto command_line = [&] { return joined_command_line(argc, argv); };
  // Registered in this order, which is the order `rsym --help` lists them in.
  const Subcommand subcommands[] = {
      {registered(app, detect, add_detect_command), [&] { return run_detect_command(detect, command_line()); }},
      {registered(app, batch, add_batch_command), [&] { return run_batch_command(batch, command_line()); }},
      {registered(app, merge, add_merge_command), [&] { return run_merge_command(merge); }},
      {registered(app, eval, add_eval_command), [&] { return run_eval_command(eval); }},
      {registered(app, reclassify, add_reclassify_command), [&] { return run_reclassify_command(reclassify); }},
      {registered(app, export_command, add_export_command), [&] { return run_export_command(export_command); }},
      {add_render_subcommand(app, render_line), [&] { return run_render(render_line); }},
      {registered(app, view, add_view_command), [&] { return run_view_command(view); }},
      {registered(app, shapes, add_shapes_command), [&] { return run_shapes_command(shapes); }},
  };
  // Set after the subcommands are registered: CLI11 copies the parent's footer into each new one.
  set_help_examples(app,
                    {{"rsym detect builtin:cube -o cube.h5", "one shape into an HDF5 file"},
                     {"rsym render cube.h5 --field slippability -o cube.png", "look at it"},
                     {"rsym batch datasets.txt -o RES", "every shape of a manifest"},
                     {"rsym eval RES datasets.txt", "recall against the ground truth"}},
                    "rsym COMMAND --help gives each command's options and examples.");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, e, argc, argv);
  }

  for (const Subcommand& subcommand : subcommands)
    if (subcommand.command->parsed()) return subcommand.run();
  return kExitUsage;
}
