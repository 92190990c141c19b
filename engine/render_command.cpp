#include "engine/render_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include <CLI/CLI.hpp>

#include "engine/cli_checks.h"
#include "engine/cli_help.h"
#include "engine/command_errors.h"
#include "engine/interrupt.h"
#include "io/output_file.h"
#include "engine/vertex_fields.h"
#include "kernels/errors.h"
#include "kernels/symmetry_factored_embedding.h"

namespace rsym {
namespace {

constexpr Rgb kInk = {30, 30, 30};
constexpr Rgb kSwatchFrame = {90, 90, 90};
constexpr Rgb kHasImageColour = {240, 150, 30};
constexpr Rgb kNoImageColour = {175, 175, 175};
constexpr Rgb kMarkerColour = {0, 0, 0};
constexpr Rgb kImageMarkerColour = {200, 0, 200};
constexpr Rgb kMarkerHalo = {255, 255, 255};

std::string format_number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

// A point to mark on the mesh (the --from vertex, its images).
struct Marker {
  Eigen::Vector3d position;
  Rgb colour;
};

// What the strip under the mesh shows.
struct Legend {
  std::string title;
  struct Entry {
    Rgb colour;
    std::string label;
    bool disc = false;  // a marker (disc) rather than a surface swatch
  };
  std::vector<Entry> entries;  // laid out in two columns
  bool colour_bar = false;     // distance_colour from 0 to bar_maximum
  double bar_maximum = 1;
  bool bar_clipped = false;    // values above bar_maximum exist (shown red): label ">= max"
};

// The picture's text size: font pixels of 2 at 600 and 800 px, 1 below 525 px.
int text_scale(int width) { return std::clamp(static_cast<int>(std::lround(width / 350.0)), 1, 4); }

int legend_height(const Legend& legend, int scale) {
  const int row = 10 * scale;
  int height = 3 * scale + row;  // margin + title row
  if (legend.colour_bar) height += 6 * scale + 3 * scale + row;
  height += row * static_cast<int>((legend.entries.size() + 1) / 2);
  return height + 2 * scale;
}

void draw_legend(RasterImage& image, int top, const Legend& legend, int scale) {
  const int margin = 4 * scale, row = 10 * scale;
  int y = top + 3 * scale;
  const int max_chars = std::max(1, (image.width() - 2 * margin) / (kGlyphAdvance * scale));
  std::string title = legend.title;
  if (static_cast<int>(title.size()) > max_chars) title = title.substr(0, std::max(0, max_chars - 3)) + "...";
  draw_text(image, margin, y, title, kInk, scale);
  y += row;
  if (legend.colour_bar) {
    const int x0 = margin, x1 = image.width() - margin, bar = 6 * scale;
    for (int x = x0; x < x1; ++x)
      fill_rectangle(image, x, y, x + 1, y + bar, distance_colour(double(x - x0) / std::max(1, x1 - x0 - 1)));
    draw_rectangle_outline(image, x0 - 1, y - 1, x1 + 1, y + bar + 1, kSwatchFrame);  // around the bar
    y += bar + 3 * scale;
    const std::string low = "0", mid = format_number(legend.bar_maximum / 2),
                      high = (legend.bar_clipped ? ">= " : "") + format_number(legend.bar_maximum);
    draw_text(image, x0, y, low, kInk, scale);
    draw_text(image, (x0 + x1 - text_width(mid, scale)) / 2, y, mid, kInk, scale);
    draw_text(image, x1 - text_width(high, scale), y, high, kInk, scale);
    y += row;
  }
  const int column_width = (image.width() - 2 * margin) / 2, swatch = 7 * scale;
  for (std::size_t i = 0; i < legend.entries.size(); ++i) {
    const Legend::Entry& entry = legend.entries[i];
    const int x = margin + static_cast<int>(i % 2) * column_width;
    const int ey = y + static_cast<int>(i / 2) * row;
    if (entry.disc) {
      draw_disc(image, x + swatch / 2.0, ey + swatch / 2.0, swatch / 2.0, kMarkerHalo);
      draw_disc(image, x + swatch / 2.0, ey + swatch / 2.0, swatch / 2.0 - 1.5, entry.colour);
    } else {
      fill_rectangle(image, x, ey, x + swatch, ey + swatch, entry.colour);
      draw_rectangle_outline(image, x, ey, x + swatch, ey + swatch, kSwatchFrame);
    }
    draw_text(image, x + swatch + 2 * scale, ey, entry.label, kInk, scale);
  }
}

void draw_marker(RasterImage& image, const MeshRendering& rendering, const Marker& marker, int scale) {
  const Eigen::Vector3d p = rendering.projection.project(marker.position);
  const double radius = 2.5 * scale;
  draw_disc(image, p.x(), p.y(), radius + 1.5, kMarkerHalo);
  draw_disc(image, p.x(), p.y(), radius, marker.colour);
  // Hidden behind the mesh: a ring (the halo colour punched into the middle).
  if (!rendering.is_visible(marker.position)) draw_disc(image, p.x(), p.y(), radius - 1.5, kMarkerHalo);
}

std::string shape_name(const ResultFileReader& file) {
  const std::string& input = file.header().input_path;
  return std::filesystem::path(input.empty() ? file.path() : input).filename().string();
}

// The colours, legend and markers of one field.
struct FieldPicture {
  std::vector<Rgb> sample_colours;
  Legend legend;
  std::vector<Marker> markers;
};

FieldPicture slippability_picture(const ResultFileReader& file) {
  FieldPicture picture;
  const ResultSlippage& slippage = file.slippage();
  const std::vector<std::uint8_t>& classes = slippage.slippability;
  picture.sample_colours = slippability_colours(classes);
  std::string title = shape_name(file) + ": slippability";
  if (slippage.threshold) title += ", threshold " + format_number(*slippage.threshold);
  picture.legend.title = title;
  std::array<int, 4> count{};
  for (std::uint8_t t : classes) ++count[t];
  for (int t = 0; t < 4; ++t)
    picture.legend.entries.push_back(
        {kSlippabilityColours[t], std::to_string(t) + "-slippable (" + std::to_string(count[t]) + ")"});
  return picture;
}

FieldPicture sfe_picture(const ResultFileReader& file, const ResultsMesh& results, int from_vertex, double clip_quantile) {
  FieldPicture picture;
  const SfeDistanceColours sfe = sfe_distance_colours(file, results, from_vertex, clip_quantile);
  picture.sample_colours = sfe.sample_colours;
  picture.legend.bar_clipped = sfe.clipped;
  picture.legend.title = shape_name(file) + ": SFE distance from vertex " + std::to_string(from_vertex);
  picture.legend.colour_bar = true;
  picture.legend.bar_maximum = sfe.maximum;
  picture.legend.entries.push_back({kMarkerColour, "vertex " + std::to_string(from_vertex), true});
  picture.markers.push_back({results.mesh.vertices.row(from_vertex).transpose(), kMarkerColour});
  return picture;
}

FieldPicture pairs_picture(const ResultFileReader& file, const ResultsMesh& results, int from_vertex) {
  FieldPicture picture;
  const std::size_t num_samples = results.sample_vertex.size();
  const SymmetricPairTable& pairs = file.discrete().pairs;  // sample and image checked in [0, S)
  const int from_sample = from_vertex >= 0 ? checked_from_vertex(file, results, from_vertex) : -1;
  std::vector<bool> has_image(num_samples, false);
  std::set<int> images_of_from;
  std::set<int> maps;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const int sample = pairs.sample[p], image = pairs.image[p];
    maps.insert(pairs.map[p]);
    if (sample == image) continue;  // the identity is no symmetric image
    has_image[static_cast<std::size_t>(sample)] = true;
    if (sample == from_sample) images_of_from.insert(image);
  }
  picture.sample_colours.resize(num_samples);
  std::size_t with_image = 0;
  for (std::size_t i = 0; i < num_samples; ++i) {
    picture.sample_colours[i] = has_image[i] ? kHasImageColour : kNoImageColour;
    with_image += has_image[i];
  }
  picture.legend.title = shape_name(file) + ": symmetric pairs (" + std::to_string(pairs.size()) + " pairs, " +
                         std::to_string(maps.size()) + " maps)";
  picture.legend.entries.push_back({kHasImageColour, "has an image (" + std::to_string(with_image) + ")"});
  picture.legend.entries.push_back({kNoImageColour, "no image (" + std::to_string(num_samples - with_image) + ")"});
  if (from_sample >= 0) {
    picture.legend.entries.push_back({kMarkerColour, "vertex " + std::to_string(from_vertex), true});
    picture.legend.entries.push_back(
        {kImageMarkerColour, "its images (" + std::to_string(images_of_from.size()) + ")", true});
    picture.markers.push_back({results.mesh.vertices.row(from_vertex).transpose(), kMarkerColour});
    for (int image : images_of_from)
      picture.markers.push_back(
          {results.mesh.vertices.row(results.sample_vertex[image]).transpose(), kImageMarkerColour});
  }
  return picture;
}

}  // namespace

RasterImage render_results(const ResultFileReader& file, const RenderOptions& options) {
  if (options.field != "slippability" && options.field != "sfe" && options.field != "pairs")
    throw InvalidInputException(file.path() + ": unknown field '" + options.field +
                                "' (available: slippability, sfe, pairs)");
  const ResultsMesh results = read_results_mesh(file);
  const int from_vertex = resolve_from_vertex(file, options.from);
  FieldPicture picture;
  if (options.field == "slippability") picture = slippability_picture(file);
  else if (options.field == "sfe") picture = sfe_picture(file, results, from_vertex, options.clip_quantile);
  else picture = pairs_picture(file, results, from_vertex);

  const int scale = text_scale(options.view.width);
  const int strip = options.legend ? legend_height(picture.legend, scale) : 0;
  MeshViewOptions view = options.view;
  view.height = std::max(1, options.view.height - strip);
  const MeshRendering rendering = render_mesh(results.mesh, spread_to_vertices(results, picture.sample_colours), view);
  RasterImage figure(options.view.width, options.view.height, options.view.background);
  draw_image(figure, rendering.image, 0, 0);
  for (const Marker& marker : picture.markers) draw_marker(figure, rendering, marker, scale);
  if (options.legend) draw_legend(figure, view.height, picture.legend, scale);
  return figure;
}

int run_render(const std::string& results_path, const RenderOptions& options, const std::string& png_path) {
  if (options.field == "sfe" && !options.from.given()) {
    std::fprintf(stderr, "rsym: error: render --field sfe needs --from VERTEX (a processed-mesh vertex index) "
                         "or --from-input VERTEX (an input-file vertex index)\n");
    return kExitUsage;
  }
  install_exit_on_interrupt(png_path);
  return run_reporting_errors([&] {
    check_output_is_not_input(png_path, {results_path});
    const ResultFileReader file(results_path, options.scale);
    const RasterImage figure = render_results(file, options);
    write_png(png_path, figure);
    std::printf("wrote %s: %d x %d, field %s\n", png_path.c_str(), figure.width(), figure.height(),
                options.field.c_str());
    return static_cast<int>(kExitSuccess);
  });
}

CLI::App* add_render_subcommand(CLI::App& app, RenderCommandLine& line) {
  CLI::App* render = app.add_subcommand("render", "Draw a results file's mesh in a field's colours as a PNG");
  render->add_option("results", line.results_path, "rsym results file (.h5)")->required();
  render->add_option("--field", line.options.field, "slippability, sfe (needs --from) or pairs")
      ->check(CLI::IsMember({"slippability", "sfe", "pairs"}))
      ->capture_default_str();
  add_scale_option(*render, line.options.scale);
  add_from_vertex_options(*render, line.options.from,
                          "processed-mesh vertex (row of /mesh/vertices) the sfe distance is measured from; "
                          "for pairs, whose images are marked");
  render->add_option("--clip-quantile", line.options.clip_quantile,
                     "sfe: the colour bar's red end is this quantile of the distances (1 = the largest)")
      ->check(finite_range(0.5, 1.0))
      ->capture_default_str();
  render->add_option("-o,--output", line.png_path, "output PNG (written as OUT.tmp.<pid>.<random>, then renamed)")->required();
  render->add_option("--view", line.view, "camera azimuth,elevation in degrees")
      ->expected(2)
      ->delimiter(',')
      ->check(finite_range(-360.0, 360.0))
      ->capture_default_str();
  render->add_option("--up", line.up, "axis pointing up in the picture: x, y or z")
      ->check(CLI::IsMember({"x", "y", "z"}))
      ->capture_default_str();
  render->add_option("--width", line.options.view.width, "picture width in pixels")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  render->add_option("--height", line.options.view.height, "picture height in pixels")
      ->check(CLI::Range(64, 4096))
      ->capture_default_str();
  render->add_flag("--perspective", line.options.view.perspective, "perspective instead of orthographic");
  render->add_option("--background", line.background, "white or grey")
      ->check(CLI::IsMember({"white", "grey"}))
      ->capture_default_str();
  render->add_flag("--no-legend", line.no_legend, "mesh only: no title, legend or colour bar");
  set_help_examples(*render,
                    {{"rsym render cat0.h5 --field slippability -o slip.png", "the four classes (Fig. 1-4)"},
                     {"rsym render cat0.h5 --field sfe --from-input 1200 -o sfe.png", "SFE distance (Fig. 5)"},
                     {"rsym render cat0.h5 --field pairs --from-input 1200 -o pairs.png", "a point's images"}});
  return render;
}

int run_render(const RenderCommandLine& line) {
  RenderOptions options = line.options;
  options.view.azimuth_degrees = line.view.at(0);
  options.view.elevation_degrees = line.view.at(1);
  options.view.up_axis = line.up == "x" ? 0 : line.up == "y" ? 1 : 2;
  options.view.background = line.background == "grey" ? Rgb{235, 235, 235} : Rgb{255, 255, 255};
  options.legend = !line.no_legend;
  return run_render(line.results_path, options, line.png_path);
}

}  // namespace rsym
