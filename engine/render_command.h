// `rsym render OUT.h5 --field slippability|sfe|pairs [--from VERTEX] -o fig.png`: a shaded
// picture of a results file's processed mesh in a field's colours, with a title and a legend
// or colour bar in a strip under the mesh. CPU only (io/mesh_renderer.h); usage, colours and
// views are documented in docs/RENDER.md.
//
// Fields (each a sample field; a vertex shows its nearest sample, engine/vertex_fields.h):
//   slippability  /slippage/slippability: white 0-, red 1-, green 2-, blue 3-slippable.
//   sfe           the SFE distance (Euclidean distance of /sfe/embedding rows, paper Section
//                 4.2) from the sample owning vertex --from to every sample, blue (0) to red
//                 (the clip_quantile of the distances and beyond), with a colour bar; --from
//                 is marked.
//   pairs         /discrete/pairs: orange where a sample has at least one detected symmetric
//                 image (another sample), grey where it has none; with --from, the marked
//                 vertex's sample and its images are drawn as markers.
// Markers are filled discs where the point is visible and rings where the mesh hides it.
#pragma once

#include <string>
#include <vector>

#include "engine/vertex_fields.h"
#include "io/mesh_renderer.h"
#include "io/raster_image.h"
#include "io/result_reader.h"

namespace CLI {
class App;
}

namespace rsym {

struct RenderOptions {
  std::string field = "slippability";  // slippability | sfe | pairs
  FromVertexOption from;                // --from / --from-input (engine/vertex_fields.h): required
                                        // by sfe, optional for pairs, ignored otherwise
  double clip_quantile = kDefaultSfeClipQuantile;  // sfe: the colour bar ends (red) at this
                                        // quantile of the distances, larger ones saturate; 1 = the
                                        // largest (vertex_fields.h says why the median)
  MeshViewOptions view;                 // picture size (whole figure), camera, background
  bool legend = true;                   // false: the mesh fills the whole picture, no text
  int scale = 0;                        // the scale read from a results file of several
};

// The figure for `file` (whole picture, view.width x view.height). Throws
// InvalidInputException "FILE: problem" for a missing or malformed dataset, an unknown
// field, a missing or out-of-range --from / --from-input.
RasterImage render_results(const ResultFileReader& file, const RenderOptions& options);

// Renders `results_path` and writes the PNG (tmp + rename). Prints one summary line. Returns
// an exit code: 0, 2 (sfe without --from), 3 (bad results file), 4 (PNG not written).
int run_render(const std::string& results_path, const RenderOptions& options, const std::string& png_path);

// The command line of `rsym render`, filled in by CLI11.
struct RenderCommandLine {
  std::string results_path;
  std::string png_path;
  RenderOptions options;
  std::vector<double> view = {35, 25};  // --view AZIMUTH,ELEVATION in degrees
  std::string up = "z";                 // --up x|y|z
  std::string background = "white";     // --background white|grey
  bool no_legend = false;
};

// Adds the `render` sub-command to `app`, its options bound to `line` (which must outlive
// parsing). main() then calls run_render(line) when the sub-command was parsed.
CLI::App* add_render_subcommand(CLI::App& app, RenderCommandLine& line);

// run_render(results, options, png) with the view options of `line` applied.
int run_render(const RenderCommandLine& line);

}  // namespace rsym
