// The per-vertex fields rsym shows on the mesh of a results file (docs/FORMAT.md): `rsym
// export` writes them as PLY vertex colours and scalar properties, `rsym render` as pictures.
// Every field is a sample field spread to the vertices by nearest sample
// (kernels/nearest_sample.h), so both commands give a vertex the same value.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/raster_image.h"
#include "io/result_reader.h"
#include "kernels/triangle_mesh.h"

namespace CLI {
class App;
}

namespace rsym {

// The paper's slippability colours (Section 5.2): white 0, red 1, green 2, blue 3.
constexpr std::array<Rgb, 4> kSlippabilityColours = {
    {{255, 255, 255}, {220, 30, 30}, {30, 170, 40}, {30, 70, 220}}};
// Vertices no sample reaches (a component without samples).
constexpr Rgb kNoSampleColour = {128, 128, 128};

// The processed mesh of a results file and which sample owns each vertex.
struct ResultsMesh {
  TriangleMesh mesh;               // V x 3 vertices, F x 3 faces
  std::vector<int> sample_vertex;  // S: processed vertex of each sample
  std::vector<int> vertex_sample;  // V: nearest sample of each vertex along edges, -1 if none
};

// The file's mesh and samples (checked by the reader), with the nearest sample of each vertex.
// Throws InvalidInputException "FILE: problem" (missing dataset, bad shape or index).
ResultsMesh read_results_mesh(const ResultFileReader& file);

// Per-vertex colours: vertex v takes sample_colours[vertex_sample[v]], kNoSampleColour if no
// sample owns it. sample_colours has one colour per sample.
std::vector<Rgb> spread_to_vertices(const ResultsMesh& results, const std::vector<Rgb>& sample_colours);

// One colour per sample from its slippability class (kSlippabilityColours).
std::vector<Rgb> slippability_colours(const std::vector<std::uint8_t>& classes);

// The colour map of distance fields, t in [0, 1] (clamped): blue (0) - cyan - green - yellow -
// red (1), piecewise linear between those five.
Rgb distance_colour(double t);

// The sample owning processed-mesh vertex `vertex` (the --from of export and render). Throws
// InvalidInputException naming the file when the vertex is out of range or has no sample.
int checked_from_vertex(const ResultFileReader& file, const ResultsMesh& results, int vertex);

// The point a distance field is measured from, named on the command line either way.
struct FromVertexOption {
  int processed_vertex = -1;  // --from: a processed-mesh vertex (row of /mesh/vertices); -1: not given
  int input_vertex = -1;      // --from-input: a vertex of the INPUT mesh file; -1: not given
  bool given() const { return processed_vertex >= 0 || input_vertex >= 0; }
};

// Adds --from (help `from_help`) and --from-input (the same point by its input-file vertex
// index; excludes --from) to `command`, bound to `from`, which must outlive parsing.
void add_from_vertex_options(CLI::App& command, FromVertexOption& from, const std::string& from_help);

// Adds --scale (which scale of a results file of several to read, 0 first; io/result_schema.h) to
// `command`, bound to `scale`, which must outlive parsing.
void add_scale_option(CLI::App& command, int& scale);

// The processed vertex `from` names: --from as given, --from-input through
// /mesh/nearest_processed_vertex, -1 when neither is given. Throws InvalidInputException
// naming the file when the input vertex is out of range.
int resolve_from_vertex(const ResultFileReader& file, const FromVertexOption& from);

// The results mesh in the INPUT file's units: the processed coordinates divided by the file's
// area_scale (preparation only scales, so this inverts it up to rounding). When /mesh/input_vertex
// is a bijection (the processed mesh is the input's vertices, not remeshed, none dropped or
// split) the mesh is on the input's vertex ids: vertex u is input vertex u, the faces renumbered
// to match (in the processed, consistent orientation). Otherwise it stays the processed mesh.
struct InputUnitsMesh {
  TriangleMesh mesh;                  // V_out x 3 (input units), F x 3
  bool on_input_ids = false;          // vertex u is input-file vertex u
  std::vector<int> processed_vertex;  // V_out: the processed vertex of each output vertex
  std::vector<int> input_vertex;      // V_out: the input-file vertex of each output vertex (nearest)
};
// Throws InvalidInputException naming the file when /mesh/input_vertex is missing, of the wrong
// length or out of range.
InputUnitsMesh input_units_mesh(const ResultFileReader& file);

// /mesh/input_vertex, checked: one entry per processed vertex, each in [0, V_input).
const std::vector<int>& checked_input_vertex(const ResultFileReader& file);

// Per sample, the number of distinct images it has over /discrete/pairs (0 without /discrete).
std::vector<int> sample_image_counts(const ResultFileReader& file, int num_samples);

// Per sample of `queries`, its distinct images under every mapped disk of /discrete/pairs that
// contains it (kernels/disk_images.h, on the file's /geodesics and radius r), increasing; all
// empty without /discrete or pairs. What `rsym export --field images` writes and `rsym eval`'s
// best of K scores.
std::vector<std::vector<int>> sample_disk_images(const ResultFileReader& file, const std::vector<int>& queries);

// The distinct (input_vertex, image_input_vertex) rows of sample_disk_images over every sample:
// each input vertex takes the images of its nearest processed vertex's nearest sample (along
// edges), each image sample mapped to its input vertex; sorted. Empty without /discrete.
std::vector<std::array<int, 2>> input_vertex_disk_images(const ResultFileReader& file);

// The distinct (input_vertex, image_input_vertex, map) rows of /discrete/pairs, the samples
// mapped to input-file vertices through /samples/vertex and /mesh/input_vertex, sorted
// lexicographically. Empty without /discrete.
std::vector<std::array<int, 3>> input_vertex_pairs(const ResultFileReader& file);

// The SFE distance (the file's embedding) from the sample owning processed vertex `from_vertex`
// to every sample (S values). Throws as checked_from_vertex, and when the file has no /sfe.
Eigen::VectorXd sfe_distances_from_vertex(const ResultFileReader& file, const ResultsMesh& results, int from_vertex);

// The SFE distance (paper Section 4.2; the file's embedding) from the sample owning `from_vertex`
// to every sample, as colours: distance / maximum through distance_colour, where maximum is
// the clip_quantile-quantile of the distances (in (0, 1]; larger distances are red too).
//
// The default clip is the median: SFE distances are heavy-tailed. Samples without any detected
// image diffuse only along the surface and sit far from every class, several times the body's
// median distance away; a clip near the largest distance would make those few samples the red
// end and leave the body and the marked class both blue. With the bar ending at the median,
// every sample at least as far as the typical one is red and the marked point's class shows
// blue to green.
constexpr double kDefaultSfeClipQuantile = 0.5;
struct SfeDistanceColours {
  std::vector<Rgb> sample_colours;  // S
  double maximum = 1;               // the distance shown as red
  bool clipped = false;             // some distances exceed maximum
};
SfeDistanceColours sfe_distance_colours(const ResultFileReader& file, const ResultsMesh& results, int from_vertex,
                                        double clip_quantile);

// 3 bytes (r, g, b) per colour, as write_colored_ply takes them.
std::vector<std::uint8_t> rgb_bytes(const std::vector<Rgb>& colours);

}  // namespace rsym
