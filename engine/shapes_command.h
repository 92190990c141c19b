// `rsym shapes`: lists the built-in example shapes (kernels/shape_generators.h), one per line,
// as the "builtin:NAME" inputs detect and batch accept.
#pragma once

namespace CLI {
class App;
}

namespace rsym {

struct ShapesCommand {
  CLI::App* command = nullptr;
};

// Registers the `shapes` subcommand on `app`.
void add_shapes_command(CLI::App& app, ShapesCommand& shapes);

// Prints the list. Returns an exit code (engine/exit_codes.h): always 0.
int run_shapes_command(const ShapesCommand& shapes);

}  // namespace rsym
