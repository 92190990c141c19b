#include "engine/export_command.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <CLI/CLI.hpp>

#include "engine/cli_help.h"
#include "engine/command_errors.h"
#include "engine/exit_codes.h"
#include "engine/interrupt.h"
#include "io/output_file.h"
#include "io/ply_writer.h"
#include "io/result_reader.h"
#include "io/text_file.h"
#include "kernels/errors.h"

namespace rsym {
namespace {

constexpr std::array<const char*, 3> kPairColumns = {"input_vertex", "image_input_vertex", "map"};
constexpr std::array<const char*, 2> kImageColumns = {"input_vertex", "image_input_vertex"};
constexpr std::uint8_t kNoSlippability = 255;  // a vertex no sample reaches

// The PLY's vertex properties, per output vertex of `mesh` (its nearest sample's values).
std::vector<PlyVertexProperty> vertex_properties(const ResultFileReader& file, const ResultsMesh& results,
                                                 const InputUnitsMesh& mesh, const ExportCommand& command,
                                                 int from_vertex) {
  const int num_out = mesh.mesh.num_vertices();
  std::vector<int> sample(num_out);
  for (int u = 0; u < num_out; ++u) sample[u] = results.vertex_sample[mesh.processed_vertex[u]];

  std::vector<Rgb> sample_colours;
  if (command.field == "slippability") {
    sample_colours = slippability_colours(file.slippage().slippability);
  } else {
    // The same colour map as `rsym render --field sfe` (Fig. 5: blue small to red large).
    sample_colours = sfe_distance_colours(file, results, from_vertex, kDefaultSfeClipQuantile).sample_colours;
  }
  std::vector<Rgb> colours(num_out, kNoSampleColour);
  for (int u = 0; u < num_out; ++u)
    if (sample[u] >= 0) colours[u] = sample_colours.at(sample[u]);
  std::vector<PlyVertexProperty> properties = rgb_properties(rgb_bytes(colours));

  const ResultSlippage& slippage = file.slippage();
  std::vector<std::uint8_t> classes(num_out, kNoSlippability);
  for (int u = 0; u < num_out; ++u)
    if (sample[u] >= 0) classes[u] = slippage.slippability[sample[u]];
  properties.push_back({"slippability", std::move(classes)});

  const auto per_vertex = [&](auto value_of_sample) {
    std::vector<float> values(num_out, std::numeric_limits<float>::quiet_NaN());
    for (int u = 0; u < num_out; ++u)
      if (sample[u] >= 0) values[u] = static_cast<float>(value_of_sample(sample[u]));
    return values;
  };
  const int num_mu = std::min<int>(3, static_cast<int>(slippage.eigenvalues.cols()));
  for (int k = 0; k < num_mu; ++k)
    properties.push_back({"mu" + std::to_string(k + 1), per_vertex([&](int s) { return slippage.eigenvalues(s, k); })});
  if (from_vertex >= 0) {
    const Eigen::VectorXd distance = sfe_distances_from_vertex(file, results, from_vertex);
    properties.push_back({"sfe_distance", per_vertex([&](int s) { return distance[s]; })});
  }
  const std::vector<int> images = sample_image_counts(file, static_cast<int>(results.sample_vertex.size()));
  std::vector<std::int32_t> image_count(num_out, 0);
  for (int u = 0; u < num_out; ++u)
    if (sample[u] >= 0) image_count[u] = images[sample[u]];
  properties.push_back({"image_count", std::move(image_count)});
  if (!mesh.on_input_ids)
    properties.push_back({"input_vertex", std::vector<std::int32_t>(mesh.input_vertex.begin(), mesh.input_vertex.end())});
  return properties;
}

int export_ply(const ResultFileReader& file, const ExportCommand& command) {
  const ResultsMesh results = read_results_mesh(file);
  const int from_vertex = resolve_from_vertex(file, command.from);
  const InputUnitsMesh mesh = input_units_mesh(file);
  const std::vector<PlyVertexProperty> properties = vertex_properties(file, results, mesh, command, from_vertex);
  const char* ids = mesh.on_input_ids
                        ? "input units, input vertex ids"
                        : "input units, the processed mesh (remeshed or repaired: not the input's vertices); "
                          "property input_vertex is each vertex's nearest input vertex";
  write_ply(command.output_path, mesh.mesh, properties, {std::string("rsym export: ") + ids});
  std::string names;
  for (std::size_t p = 3; p < properties.size(); ++p) names += " " + properties[p].name;
  std::printf("wrote %s: %d vertices (%s), coloured by %s; properties%s\n", command.output_path.c_str(),
              mesh.mesh.num_vertices(), ids, command.field.c_str(), names.c_str());
  return static_cast<int>(kExitSuccess);
}

// --field map: symmetry map `command.map` on the input's vertex ids, one line per vertex.
int export_map(const ResultFileReader& file, const ExportCommand& command) {
  const std::vector<SymmetryMapRecord> none;
  const std::vector<SymmetryMapRecord>& maps = file.has_discrete() ? file.discrete().symmetry_maps : none;
  if (maps.empty())
    throw InvalidInputException(file.path() + ": no symmetry maps (/discrete/symmetry_maps is absent or empty)");
  if (command.map < 0 || command.map >= static_cast<int>(maps.size()))
    throw InvalidInputException(file.path() + ": no symmetry map " + std::to_string(command.map) + " (the file has " +
                                std::to_string(maps.size()) + ", numbered from 0)");
  const SymmetryMapRecord& map = maps[command.map];
  write_text_file_atomic(command.output_path, map_text(map.image));
  std::printf("wrote %s: symmetry map %d of %zu (%s), %zu input vertices, %d with an image\n",
              command.output_path.c_str(), command.map, maps.size(),
              map.orientation > 0 ? "orientation preserving" : "orientation reversing", map.image.size(),
              map.domain_vertices);
  return static_cast<int>(kExitSuccess);
}

}  // namespace

std::string map_text(const std::vector<int>& image) {
  std::string text;
  text.reserve(image.size() * 6);
  for (int v : image) text += std::to_string(v) + "\n";
  return text;
}

namespace {

// A header line of the columns, then one comma-separated line per row.
template <std::size_t N>
std::string rows_csv(const std::array<const char*, N>& columns, const std::vector<std::array<int, N>>& rows) {
  std::string text;
  for (std::size_t c = 0; c < N; ++c) text += std::string(c ? "," : "") + columns[c];
  text += "\n";
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < N; ++c) text += (c ? "," : "") + std::to_string(row[c]);
    text += "\n";
  }
  return text;
}

// {"columns": [...], "rows": [[...], ...]}.
template <std::size_t N>
std::string rows_json(const std::array<const char*, N>& columns, const std::vector<std::array<int, N>>& rows) {
  std::string text = "{\"columns\": [";
  for (std::size_t c = 0; c < N; ++c) text += std::string(c ? ", " : "") + "\"" + columns[c] + "\"";
  text += "],\n \"rows\": [";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    text += std::string(i ? ",\n  " : "\n  ") + "[";
    for (std::size_t c = 0; c < N; ++c) text += (c ? ", " : "") + std::to_string(rows[i][c]);
    text += "]";
  }
  text += rows.empty() ? "]}\n" : "\n ]}\n";
  return text;
}

}  // namespace

std::string pairs_csv(const std::vector<std::array<int, 3>>& rows) { return rows_csv(kPairColumns, rows); }

std::string pairs_json(const std::vector<std::array<int, 3>>& rows) { return rows_json(kPairColumns, rows); }

std::string images_csv(const std::vector<std::array<int, 2>>& rows) { return rows_csv(kImageColumns, rows); }

std::string images_json(const std::vector<std::array<int, 2>>& rows) { return rows_json(kImageColumns, rows); }

void add_export_command(CLI::App& app, ExportCommand& export_command) {
  CLI::App* command = app.add_subcommand(
      "export", "Write the results on the input mesh: a PLY with colours and per-vertex fields, or the pairs as CSV/JSON");
  command->add_option("results", export_command.results_path, "rsym results file (.h5)")->required();
  CLI::Option* format = command->add_option("--format", export_command.format,
                      "ply: the mesh with vertex fields; csv or json: the distinct pairs on input vertex ids")
      ->check(CLI::IsMember({"ply", "csv", "json"}))
      ->capture_default_str();
  command->add_option("--field", export_command.field,
                      "ply colours: slippability, or sfe (needs --from); map: a text file of symmetry map --map, "
                      "one line per input vertex (its image's input vertex id, -1 where undefined); images (with "
                      "--format csv or json): every input vertex's images under the mapped disks that contain it")
      ->check(CLI::IsMember({"slippability", "sfe", "map", "images"}))
      ->capture_default_str();
  command->add_option("--map", export_command.map,
                      "--field map: which symmetry map (row of /discrete/symmetry_maps, 0 = the largest domain)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_scale_option(*command, export_command.scale);
  add_from_vertex_options(*command, export_command.from,
                          "the processed-mesh vertex (row of /mesh/vertices) SFE distances are measured from "
                          "(the ply's sfe_distance and --field sfe)");
  command->add_option("-o,--output", export_command.output_path, "output file (written to OUT.tmp.<pid>.<random>, then renamed)")
      ->required();
  command->callback([&export_command, format] {
    if (export_command.field == "map" && format->count() > 0)
      throw CLI::ValidationError("--format", "--field map writes a map file; --format does not apply");
    if (export_command.field == "images" && export_command.format == "ply")
      throw CLI::ValidationError("--field", "--field images writes rows: give --format csv or json");
    if (export_command.field != "map" && export_command.map != 0)
      throw CLI::ValidationError("--map", "--map needs --field map");
    if (export_command.format == "ply" && export_command.field == "sfe" && !export_command.from.given())
      throw CLI::ValidationError("--from", "--field sfe needs --from VERTEX or --from-input VERTEX");
  });
  set_help_examples(*command,
                    {{"rsym export cat0.h5 -o cat0.ply", "the input mesh with every per-vertex field"},
                     {"rsym export cat0.h5 --field sfe --from-input 1200 -o sfe.ply", "coloured by SFE distance"},
                     {"rsym export cat0.h5 --format csv -o pairs.csv", "the pairs on input vertex ids"},
                     {"rsym export cat0.h5 --field map -o cat0.map", "the dense symmetry map, a line per vertex"},
                     {"rsym export cat0.h5 --format csv --field images -o images.csv",
                      "each vertex's images under the mapped disks containing it"}});
  export_command.command = command;
}

int run_export_command(const ExportCommand& export_command) {
  const std::string& results_path = export_command.results_path;
  install_exit_on_interrupt(export_command.output_path);
  return run_reporting_errors([&] {
    check_output_is_not_input(export_command.output_path, {results_path});
    const ResultFileReader file(results_path, export_command.scale);
    if (export_command.field == "map") return export_map(file, export_command);
    if (export_command.field != "slippability" && export_command.field != "sfe" && export_command.field != "images")
      throw InvalidInputException(results_path + ": unknown field '" + export_command.field +
                                  "' (available: slippability, sfe, map, images)");
    if (export_command.format == "ply") return export_ply(file, export_command);
    if (export_command.format != "csv" && export_command.format != "json")
      throw InvalidInputException(results_path + ": unknown format '" + export_command.format +
                                  "' (available: ply, csv, json)");
    const bool csv = export_command.format == "csv";
    std::string text, what;
    if (export_command.field == "images") {
      const std::vector<std::array<int, 2>> rows = input_vertex_disk_images(file);
      text = csv ? images_csv(rows) : images_json(rows);
      what = std::to_string(rows.size()) + " distinct (vertex, image) rows";
    } else {
      const std::vector<std::array<int, 3>> rows = input_vertex_pairs(file);
      text = csv ? pairs_csv(rows) : pairs_json(rows);
      what = std::to_string(rows.size()) + " distinct pairs";
    }
    write_text_file_atomic(export_command.output_path, text);
    std::printf("wrote %s: %s on input vertex ids (%s)\n", export_command.output_path.c_str(), what.c_str(),
                export_command.format.c_str());
    return static_cast<int>(kExitSuccess);
  });
}

}  // namespace rsym
