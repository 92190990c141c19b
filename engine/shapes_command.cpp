#include "engine/shapes_command.h"

#include <cstdio>

#include <CLI/CLI.hpp>

#include "engine/cli_help.h"
#include "engine/exit_codes.h"
#include "kernels/shape_generators.h"

namespace rsym {

void add_shapes_command(CLI::App& app, ShapesCommand& shapes) {
  shapes.command = app.add_subcommand("shapes", "List the built-in example shapes");
  set_help_examples(*shapes.command, {{"rsym shapes", "their names and what each shows"},
                                      {"rsym detect builtin:torus -o torus.h5", "run one"}});
}

int run_shapes_command(const ShapesCommand&) {
  for (const ShapeInfo& info : builtin_shapes())
    std::printf("builtin:%-22s %s\n", info.name.c_str(), info.description.c_str());
  return kExitSuccess;
}

}  // namespace rsym
