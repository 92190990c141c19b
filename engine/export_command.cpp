#include "engine/export_command.h"

#include <cstdio>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/command_errors.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "engine/vertex_fields.h"
#include "io/output_file.h"
#include "io/ply_writer.h"
#include "io/result_reader.h"
#include "kernels/errors.h"

namespace rsym {

void add_export_command(CLI::App& app, ExportCommand& export_command) {
  CLI::App* command = app.add_subcommand("export", "Write a PLY whose vertex colours show a field");
  command->add_option("results", export_command.results_path, "rsym results file (.h5)")->required();
  command->add_option("--field", export_command.field, "field to colour: slippability, or sfe (needs --from)")
      ->check(CLI::IsMember({"slippability", "sfe"}))
      ->capture_default_str();
  CLI::Option* from_option = command->add_option(
      "--from", export_command.from_vertex,
      "sfe: the processed-mesh vertex (row of /mesh/vertices) distances are measured from");
  command->add_option("-o,--output", export_command.ply_path, "output PLY")->required();
  command->callback([&export_command, from_option] {
    if (export_command.field == "sfe" && from_option->count() == 0)
      throw CLI::ValidationError("--from", "--field sfe needs --from VERTEX");
  });
  export_command.command = command;
}

int run_export_command(const ExportCommand& export_command) {
  const std::string& results_path = export_command.results_path;
  const std::string& field = export_command.field;
  install_exit_on_interrupt(export_command.ply_path);
  return run_reporting_errors([&] {
    check_output_is_not_input(export_command.ply_path, {results_path});
    const ResultFileReader file(results_path);
    if (field != "slippability" && field != "sfe")
      throw InvalidInputException(results_path + ": unknown field '" + field + "' (available: slippability, sfe)");
    const ResultsMesh results = read_results_mesh(file);
    std::vector<Rgb> sample_colours;
    if (field == "slippability") {
      sample_colours = slippability_colours(file.slippage().slippability);
    } else {
      // The same colour map as `rsym render --field sfe` (Fig. 5: blue small to red large).
      sample_colours =
          sfe_distance_colours(file, results, export_command.from_vertex, kDefaultSfeClipQuantile).sample_colours;
    }
    const std::vector<Rgb> colours = spread_to_vertices(results, sample_colours);
    const TriangleMesh& mesh = results.mesh;
    write_colored_ply(export_command.ply_path, mesh, rgb_bytes(colours));
    std::printf("wrote %s: %d vertices coloured by %s\n", export_command.ply_path.c_str(), mesh.num_vertices(),
                field.c_str());
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace rsym
