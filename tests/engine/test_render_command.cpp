// `rsym render` end to end on a real detect result (builtin:cube): the PNG (decoded with
// libpng) shows the slippability classes in the proportions of the file's samples, a legend
// with the exact class colours, shading; the SFE colour bar runs blue to red and the colours
// follow a constructed embedding; pairs colour samples with images; bad input gives the
// documented exit codes and no PNG.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <filesystem>
#include <set>

#include "engine/exit_codes.h"
#include "engine/vertex_fields.h"
#include "io/raster_image.h"
#include "io/result_file.h"
#include "io/result_reader.h"
#include "tests/support/run_command.h"

using namespace rsym;
using namespace rsym::testing;
namespace fs = std::filesystem;

namespace {

constexpr int kSize = 400;  // test pictures: small and fast

// One cube detect per test process (about 5 s), copied by each test that edits it.
const fs::path& cube_results() {
  static const fs::path path = [] {
    const fs::path dir = fresh_directory("render-cube");
    const fs::path out = dir / "cube.h5";
    const CommandResult r = run_command(rsym_binary() + " detect -q builtin:cube -o " + out.string(), dir / "run");
    INFO(r.err);
    REQUIRE(r.exit_code == kExitSuccess);
    return out;
  }();
  return path;
}

fs::path copy_of_cube(const fs::path& dir) {
  const fs::path copy = dir / "cube.h5";
  fs::copy_file(cube_results(), copy, fs::copy_options::overwrite_existing);
  return copy;
}

CommandResult render(const fs::path& results, const std::string& arguments, const fs::path& png) {
  return run_command(rsym_binary() + " render " + results.string() + " --width " + std::to_string(kSize) +
                         " --height " + std::to_string(kSize) + " " + arguments + " -o " + png.string(),
                     png.parent_path() / "run");
}

// Index of the colour in `palette` whose direction (chromaticity) is nearest to `pixel`:
// shading scales a colour, so a shaded class colour keeps its direction.
int nearest_hue(Rgb pixel, const std::vector<Rgb>& palette) {
  const Eigen::Vector3d p(pixel.r, pixel.g, pixel.b);
  int best = -1;
  double best_cos = -2;
  for (std::size_t i = 0; i < palette.size(); ++i) {
    const Eigen::Vector3d c(palette[i].r, palette[i].g, palette[i].b);
    const double cosine = p.normalized().dot(c.normalized());
    if (cosine > best_cos) best_cos = cosine, best = static_cast<int>(i);
  }
  return best;
}

bool is_background(Rgb pixel) { return pixel == Rgb{255, 255, 255}; }

// The rows of the legend strip: the bottom 12% of the picture hold the whole strip at 400 px
// and no mesh (the mesh keeps a 4% margin above the strip).
int strip_top(const RasterImage& image) { return image.height() - image.height() * 12 / 100; }

bool contains_colour(const RasterImage& image, int y0, int y1, Rgb colour) {
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < image.width(); ++x)
      if (image.pixel(x, y) == colour) return true;
  return false;
}

}  // namespace

TEST_CASE("render slippability: class colours in the samples' proportions, a legend, shading", "[engine][render]") {
  const fs::path dir = fresh_directory("render-slippability");
  const fs::path results = copy_of_cube(dir);
  // A threshold at which edges and corners carry classes 0, 1 and 2 (the default one leaves
  // the cube almost entirely 3-slippable).
  REQUIRE(run_command(rsym_binary() + " reclassify " + results.string() + " --threshold 3e-3 --in-place", dir / "run").exit_code ==
          kExitSuccess);
  const fs::path png = dir / "cube.png", bare_png = dir / "bare.png";
  const CommandResult r = render(results, "--field slippability", png);
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  CHECK_FALSE(fs::exists(png.string() + ".tmp"));
  REQUIRE(render(results, "--field slippability --no-legend", bare_png).exit_code == kExitSuccess);
  const RasterImage image = read_png(png.string()), bare = read_png(bare_png.string());
  REQUIRE(image.width() == kSize);
  REQUIRE(image.height() == kSize);

  // Sample fractions per class from the file itself.
  std::array<double, 4> sample_fraction{};
  {
    const ResultFileReader file(results.string());
    const std::vector<std::uint8_t>& classes = file.slippage().slippability;
    for (std::uint8_t t : classes) sample_fraction[t] += 1.0 / classes.size();
  }
  REQUIRE(sample_fraction[3] > 0.8);
  REQUIRE(sample_fraction[1] > 0.02);

  // Surface pixels by class (hue); the cube's visible half has the same class pattern as the
  // whole (its symmetry) and Poisson samples are uniform in area, so the pixel fractions of
  // the classes are close to the sample fractions.
  const std::vector<Rgb> palette(kSlippabilityColours.begin(), kSlippabilityColours.end());
  std::array<double, 4> pixels{};
  double surface = 0;
  std::set<int> blue_levels;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const Rgb p = bare.pixel(x, y);
      if (is_background(p)) continue;
      const int c = nearest_hue(p, palette);
      pixels[c] += 1;
      surface += 1;
      if (c == 3) blue_levels.insert(p.b / 8);
    }
  REQUIRE(surface > 0.2 * kSize * kSize);  // the cube fills a good part of the picture
  const double blue = pixels[3] / surface, other = 1 - blue;
  INFO("blue pixels " << blue << ", blue samples " << sample_fraction[3]);
  CHECK(std::abs(blue - sample_fraction[3]) < 0.05);
  CHECK(other > 0.3 * (1 - sample_fraction[3]));
  CHECK(pixels[1] > 0);  // red (1-slippable) near the corners
  // Shading: the three visible faces face the eye at different angles.
  CHECK(blue_levels.size() >= 3);

  // The legend strip holds swatches in the exact (unshaded) class colours (white is the
  // background's too, so only the three others are telling), and dark text; the legend-free
  // picture has neither.
  for (int t = 1; t < 4; ++t) {
    const Rgb colour = kSlippabilityColours[t];
    INFO("class " << t);
    CHECK(contains_colour(image, strip_top(image), kSize, colour));
    CHECK_FALSE(contains_colour(bare, strip_top(bare), kSize, colour));
  }
  CHECK(contains_colour(image, strip_top(image), kSize, Rgb{30, 30, 30}));
  CHECK_FALSE(contains_colour(bare, 0, kSize, Rgb{30, 30, 30}));

  // The grey background.
  const fs::path grey = dir / "grey.png";
  REQUIRE(render(results, "--no-legend --background grey", grey).exit_code == kExitSuccess);
  CHECK(read_png(grey.string()).pixel(0, 0) == Rgb{235, 235, 235});
}

TEST_CASE("render sfe: distance from --from in blue to red, with a colour bar and a marker", "[engine][render]") {
  const fs::path dir = fresh_directory("render-sfe");
  const fs::path results = copy_of_cube(dir);
  // A constructed embedding: one coordinate, the sample's height z. The SFE distance from a
  // bottom vertex is then its height above the bottom, so the picture runs blue (bottom) to red
  // (top) with the default view (z up).
  int bottom_vertex = -1;
  {
    Eigen::MatrixXd embedding;
    {
      const ResultFileReader file(results.string());
      const VertexMatrix& vertices = file.mesh().mesh.vertices;
      const std::vector<int>& samples = file.samples().vertex;
      embedding.resize(static_cast<Eigen::Index>(samples.size()), 1);
      for (std::size_t s = 0; s < samples.size(); ++s) embedding(s, 0) = vertices(samples[s], 2);
      double lowest = 1e300;
      for (Eigen::Index v = 0; v < vertices.rows(); ++v)
        if (vertices(v, 2) < lowest) lowest = vertices(v, 2), bottom_vertex = static_cast<int>(v);
    }
    ResultFileUpdater edit(results.string());
    edit.write_embedding(embedding, Eigen::VectorXd::Ones(1), 1.0);
    edit.close();
  }
  const fs::path png = dir / "sfe.png", bare_png = dir / "bare.png";
  const std::string from = "--field sfe --from " + std::to_string(bottom_vertex);
  const CommandResult r = render(results, from, png);
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  REQUIRE(render(results, from + " --no-legend", bare_png).exit_code == kExitSuccess);
  const RasterImage image = read_png(png.string()), bare = read_png(bare_png.string());

  // Surface pixels: redness (r - b) increases upward on the picture.
  double top_redness = 0, bottom_redness = 0;
  int top = 0, bottom = 0;
  int y_min = kSize, y_max = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (!is_background(bare.pixel(x, y))) y_min = std::min(y_min, y), y_max = std::max(y_max, y);
  REQUIRE(y_max > y_min + 50);
  for (int y = y_min; y <= y_max; ++y)
    for (int x = 0; x < kSize; ++x) {
      const Rgb p = bare.pixel(x, y);
      if (is_background(p)) continue;
      const double redness = double(p.r) - double(p.b);
      if (y < y_min + (y_max - y_min) / 4) top_redness += redness, ++top;
      if (y > y_max - (y_max - y_min) / 4) bottom_redness += redness, ++bottom;
    }
  REQUIRE(top > 0);
  REQUIRE(bottom > 0);
  CHECK(top_redness / top > 50);
  CHECK(bottom_redness / bottom < -50);

  // The colour bar: a strip row whose leftmost bar pixel is the map's blue, the rightmost its
  // red, green-yellow half way.
  bool found_bar = false;
  for (int y = strip_top(image); y < kSize && !found_bar; ++y) {
    int left = -1, right = -1;
    for (int x = 0; x < kSize; ++x) {
      const Rgb p = image.pixel(x, y);
      if (p == distance_colour(0.0) && left < 0) left = x;
      if (p == distance_colour(1.0)) right = x;
    }
    if (left >= 0 && right > left + kSize / 2) {
      found_bar = true;
      const Rgb middle = image.pixel((left + right) / 2, y), expected = distance_colour(0.5);
      CHECK(std::abs(middle.r - expected.r) + std::abs(middle.g - expected.g) + std::abs(middle.b - expected.b) < 12);
    }
  }
  CHECK(found_bar);
  // Clipping at the median saturates the upper half of the cube: much more deep-red surface
  // than with --clip-quantile 1 (only the top face, whose samples all share the largest
  // distance). (The default 0.95 changes nothing here: the top face alone holds 1/6 of the
  // samples, all at the largest distance.)
  const auto deep_red_pixels = [](const RasterImage& picture) {
    int n = 0;
    for (int y = 0; y < picture.height(); ++y)
      for (int x = 0; x < picture.width(); ++x) {
        const Rgb p = picture.pixel(x, y);
        n += p.r > 3 * p.g && p.r > 3 * p.b && p.r > 60;
      }
    return n;
  };
  const fs::path clipped_png = dir / "clipped.png", unclipped_png = dir / "unclipped.png";
  REQUIRE(render(results, from + " --no-legend --clip-quantile 0.5", clipped_png).exit_code == kExitSuccess);
  REQUIRE(render(results, from + " --no-legend --clip-quantile 1", unclipped_png).exit_code == kExitSuccess);
  const int clipped_red = deep_red_pixels(read_png(clipped_png.string())),
            unclipped_red = deep_red_pixels(read_png(unclipped_png.string()));
  INFO("deep red pixels: clipped " << clipped_red << ", unclipped " << unclipped_red);
  CHECK(clipped_red > unclipped_red + 1000);

  // The marker (black) at the --from vertex is drawn with or without the legend.
  CHECK(contains_colour(bare, 0, kSize, Rgb{0, 0, 0}));

  // --from-input names the same point by its input-file index: an identical picture.
  int input_vertex = -1;
  {
    const std::vector<int> map = ResultFileReader(results.string()).mesh().nearest_processed_vertex;
    for (std::size_t i = 0; i < map.size() && input_vertex < 0; ++i)
      if (map[i] == bottom_vertex) input_vertex = static_cast<int>(i);
  }
  REQUIRE(input_vertex >= 0);  // the cube is not remeshed: every processed vertex has an input vertex
  const fs::path by_input = dir / "by-input.png";
  REQUIRE(render(results, "--field sfe --from-input " + std::to_string(input_vertex), by_input).exit_code ==
          kExitSuccess);
  // The title names the processed vertex, so the whole picture is identical.
  CHECK(read_png(by_input.string()).bytes() == image.bytes());
}

TEST_CASE("render pairs: samples with an image in orange, the rest grey", "[engine][render]") {
  const fs::path dir = fresh_directory("render-pairs");
  const fs::path results = copy_of_cube(dir);
  // Pairs for the samples of the upper half (z > centre): each paired with the next sample.
  int upper_vertex = -1;
  {
    VertexMatrix vertices;
    std::vector<int> samples;
    {
      const ResultFileReader file(results.string());
      vertices = file.mesh().mesh.vertices;
      samples = file.samples().vertex;
      REQUIRE(file.discrete().maps.size() > 0);
    }
    const double lo = vertices.col(2).minCoeff(), hi = vertices.col(2).maxCoeff();
    SymmetricPairTable pairs;
    for (std::size_t i = 0; i < samples.size(); ++i)
      if (vertices(samples[i], 2) > (lo + hi) / 2) {
        pairs.push_back(static_cast<std::int32_t>(i), static_cast<std::int32_t>((i + 1) % samples.size()), 0, 0.01);
        upper_vertex = samples[i];
      }
    ResultFileUpdater edit(results.string());  // the pairs name map 0, one of the cube's own maps
    edit.write_discrete_pairs(pairs);
    edit.close();
  }
  const fs::path png = dir / "pairs.png";
  const CommandResult r = render(results, "--field pairs --from " + std::to_string(upper_vertex), png);
  INFO(r.err);
  REQUIRE(r.exit_code == kExitSuccess);
  const RasterImage image = read_png(png.string());
  const std::vector<Rgb> palette = {{240, 150, 30}, {175, 175, 175}};
  double orange_y = 0, grey_y = 0;
  int orange = 0, grey = 0;
  for (int y = 0; y < strip_top(image); ++y)
    for (int x = 0; x < kSize; ++x) {
      const Rgb p = image.pixel(x, y);
      if (is_background(p) || std::abs(p.r - p.b) < 5) {  // grey (shaded) or background
        if (!is_background(p)) grey_y += y, ++grey;
        continue;
      }
      if (nearest_hue(p, palette) == 0) orange_y += y, ++orange;
    }
  REQUIRE(orange > 1000);
  REQUIRE(grey > 1000);
  CHECK(orange_y / orange < grey_y / grey);  // the upper half is orange
  CHECK(contains_colour(image, strip_top(image), kSize, Rgb{240, 150, 30}));  // legend swatch
}

TEST_CASE("render errors: one line, documented exit codes, no PNG", "[engine][render]") {
  const fs::path dir = fresh_directory("render-errors");
  const fs::path png = dir / "out.png";
  const auto expect_failure = [&](const std::string& results, const std::string& arguments, int code,
                                  const std::string& words) {
    const CommandResult r = run_command(rsym_binary() + " render " + results + " " + arguments + " -o " + png.string(),
                                        dir / "run");
    INFO(arguments << ": " << r.err);
    CHECK(r.exit_code == code);
    std::string message = r.err;
    while (!message.empty() && message.back() == '\n') message.pop_back();
    // Usage errors are CLI11's: the problem, then a "Run with --help" line.
    if (code == kExitUsage && message.find("\nRun with --help") != std::string::npos)
      message = message.substr(0, message.find("\nRun with --help"));
    CHECK(message.find('\n') == std::string::npos);
    CHECK(message.find(words) != std::string::npos);
    CHECK_FALSE(fs::exists(png));
    CHECK_FALSE(fs::exists(png.string() + ".tmp"));
  };
  // A results file without the discrete stages' groups.
  const fs::path without_discrete = copy_of_cube(dir);
  {
    ResultFileUpdater edit(without_discrete.string());
    edit.remove_discrete();
    edit.remove_embedding();
    edit.close();
  }
  const std::string cube = without_discrete.string();
  expect_failure((dir / "missing.h5").string(), "", kExitInvalidInput, "missing.h5");
  expect_failure(cube, "--field pairs", kExitInvalidInput, "/discrete/pairs");
  expect_failure(cube, "--field sfe --from 0", kExitInvalidInput, "/sfe/embedding");
  expect_failure(cube, "--field sfe", kExitUsage, "--from");
  expect_failure(cube, "--field nope", kExitUsage, "field");
  expect_failure(cube, "--view 10", kExitUsage, "view");
  {
    // --from out of range, on a file that has the dataset.
    const fs::path copy = copy_of_cube(dir);
    {
      const Eigen::MatrixXd embedding =
          Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(ResultFileReader(copy.string()).sizes().samples), 1);
      ResultFileUpdater edit(copy.string());
      edit.write_embedding(embedding, Eigen::VectorXd::Ones(1), 1.0);
      edit.close();
    }
    expect_failure(copy.string(), "--field sfe --from 99999999", kExitInvalidInput, "99999999");
    expect_failure(copy.string(), "--field sfe --from-input 99999999", kExitInvalidInput, "99999999");
    expect_failure(copy.string(), "--field sfe --from 0 --from-input 0", kExitUsage, "excludes");
  }
  // An unwritable destination: exit 4, nothing left.
  const fs::path unwritable = dir / "no-such-dir" / "x.png";
  const CommandResult r = run_command(rsym_binary() + " render " + cube + " -o " + unwritable.string(), dir / "run");
  CHECK(r.exit_code == kExitOutputFailed);
  CHECK(r.err.find(unwritable.string()) != std::string::npos);
  CHECK_FALSE(fs::exists(unwritable));
}
