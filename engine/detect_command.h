// `rsym detect MESH -o OUT.h5`: one shape through the detect graph, with a summary on stdout.
#pragma once

#include <string>

#include "engine/shape_state.h"

namespace CLI {
class App;
}

namespace rsym {

struct DetectCommand {
  ShapeJob job;
  int threads = 0;     // 0: all cores
  bool quiet = false;  // no progress line and no summary
  bool verbose = false;  // the start-up line lists every parameter (JSON)
  CLI::App* command = nullptr;
};

// Registers the `detect` subcommand on `app`, bound to `detect` (which must outlive parsing).
void add_detect_command(CLI::App& app, DetectCommand& detect);

// Runs a parsed detect command; `command_line` is stored in the file. Returns an exit code
// (engine/exit_codes.h); errors go to stderr as one line.
int run_detect_command(DetectCommand& detect, const std::string& command_line);

// The exit code of a shape that ended with `status`.
int exit_code_for(ShapeStatus status);

// "a b c" from argv, stored in results files.
std::string joined_command_line(int argc, char** argv);

}  // namespace rsym
