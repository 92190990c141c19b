// `rsym export OUT.h5 -o FILE [--format ply|csv|json] [--field slippability|sfe|map|images]
// [--map K] [--from VERTEX | --from-input VERTEX]`: the results on the user's own mesh.
//
//   ply   the mesh in the INPUT file's units; on the input's vertex ids when the processed
//         mesh is the input's vertices (otherwise the processed mesh, with an input_vertex
//         property giving each vertex's nearest input vertex; engine/vertex_fields.h,
//         input_units_mesh). Per vertex: colours of --field, and the scalar properties
//         slippability (uchar, 255 where no sample reaches), mu1..mu3 (float, the smallest
//         normalized eigenvalues of Eq. 9), sfe_distance (float, when --from or --from-input is
//         given) and image_count (int, the distinct pair images of the vertex's sample, the
//         disk centres' own; --field images lists the disks' images). Each vertex
//         takes its nearest sample's values.
//           slippability  white 0, red 1, green 2, blue 3 (the paper's scheme).
//           sfe           the SFE distance from the --from point, blue (small) to red (the
//                         median distance and beyond, kDefaultSfeClipQuantile), as `rsym render`.
//   csv   the distinct detected pairs on input-file vertex ids, sorted: a header line
//         `input_vertex,image_input_vertex,map`, then one row per pair.
//   json  the same rows: {"columns": [...], "rows": [[input_vertex, image_input_vertex, map], ...]}.
// --field images with csv or json: the distinct rows input_vertex,image_input_vertex, every image of
// each input vertex under the mapped disks of /discrete/pairs that contain it (its nearest
// sample's; engine/vertex_fields.h, sample_disk_images): the images `rsym eval`'s best of K scores.
// --field map writes a text file instead (no --format): one line per input vertex u, the 0-based
// input vertex id of u's image under symmetry map K (--map, default 0: the largest domain;
// /discrete/symmetry_maps), -1 where the map is undefined.
#pragma once

#include <string>

#include "engine/vertex_fields.h"

namespace CLI {
class App;
}

namespace rsym {

struct ExportCommand {
  std::string results_path;             // rsym results file (.h5)
  std::string format = "ply";           // ply | csv | json
  std::string field = "slippability";   // ply colours: slippability | sfe; map: the map file
  int map = 0;                          // --field map: row of /discrete/symmetry_maps
  int scale = 0;                        // --scale: the scale read from a file of several
  FromVertexOption from;                // sfe: the point distances are measured from
  std::string output_path;              // output file
  CLI::App* command = nullptr;
};

// Registers the `export` subcommand on `app`, bound to `export_command` (which must outlive parsing).
void add_export_command(CLI::App& app, ExportCommand& export_command);

// Runs a parsed export command and prints one summary line. Returns an exit code
// (engine/exit_codes.h); errors go to stderr as one line.
int run_export_command(const ExportCommand& export_command);

// The csv and json texts of input_vertex_pairs (engine/vertex_fields.h), as written.
std::string pairs_csv(const std::vector<std::array<int, 3>>& rows);
std::string pairs_json(const std::vector<std::array<int, 3>>& rows);
// The same for input_vertex_disk_images: columns input_vertex, image_input_vertex.
std::string images_csv(const std::vector<std::array<int, 2>>& rows);
std::string images_json(const std::vector<std::array<int, 2>>& rows);
// The map file's text: image[u] (an input vertex id or -1) on line u.
std::string map_text(const std::vector<int>& image);

}  // namespace rsym
