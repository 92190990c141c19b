// `rsym export OUT.h5 --field slippability|sfe [--from VERTEX] -o mesh.ply`: a PLY of the
// processed mesh whose vertex colours show a field; each vertex takes its nearest sample's value
// (engine/vertex_fields.h).
//   slippability  white 0, red 1, green 2, blue 3 (the paper's scheme).
//   sfe           the SFE distance from the sample owning processed-mesh vertex --from, blue
//                 (small) to red (the median distance and beyond, kDefaultSfeClipQuantile), as
//                 `rsym render --field sfe`.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace rsym {

struct ExportCommand {
  std::string results_path;             // rsym results file (.h5)
  std::string field = "slippability";   // slippability | sfe
  int from_vertex = -1;                 // sfe: a processed-mesh vertex (required)
  std::string ply_path;                 // output PLY
  CLI::App* command = nullptr;
};

// Registers the `export` subcommand on `app`, bound to `export_command` (which must outlive parsing).
void add_export_command(CLI::App& app, ExportCommand& export_command);

// Runs a parsed export command and prints one summary line. Returns an exit code
// (engine/exit_codes.h); errors go to stderr as one line.
int run_export_command(const ExportCommand& export_command);

}  // namespace rsym
