// Report charts (io/charts.h): the series land where their values say, in their colours.
#include <catch2/catch.hpp>

#include <cmath>

#include "io/charts.h"
#include "kernels/errors.h"

using namespace rsym;

namespace {

// Longest vertical run of `colour` pixels in any column, and the rows it spans.
struct Run {
  int length = 0, top = 0, bottom = 0;
};
Run longest_vertical_run(const RasterImage& image, Rgb colour) {
  Run best;
  for (int x = 0; x < image.width(); ++x) {
    int start = -1;
    for (int y = 0; y <= image.height(); ++y) {
      const bool on = y < image.height() && image.pixel(x, y) == colour;
      if (on && start < 0) start = y;
      if (!on && start >= 0) {
        if (y - start > best.length) best = {y - start, start, y - 1};
        start = -1;
      }
    }
  }
  return best;
}

// Rows holding at least `min_pixels` pixels of exactly `colour`.
std::vector<int> rows_with(const RasterImage& image, Rgb colour, int min_pixels) {
  std::vector<int> rows;
  for (int y = 0; y < image.height(); ++y) {
    int n = 0;
    for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) == colour;
    if (n >= min_pixels) rows.push_back(y);
  }
  return rows;
}

}  // namespace

TEST_CASE("bar heights are proportional to the values and share a baseline", "[charts]") {
  ChartOptions options;
  options.title = "test";
  const RasterImage image = bar_chart({"a", "b"}, {{"quarter", {0.25, 0.25}}, {"full", {1.0, 0.5}}}, options);
  CHECK(image.width() == options.width);
  const Run quarter = longest_vertical_run(image, chart_colour(0));
  const Run full = longest_vertical_run(image, chart_colour(1));
  CHECK(full.bottom == quarter.bottom);
  CHECK(double(full.length) / quarter.length == Approx(4.0).epsilon(0.03));
}

TEST_CASE("a constant curve is a horizontal line at its height; NaN leaves a gap", "[charts]") {
  ChartOptions options;
  const std::vector<double> x = {0.0, 0.1, 0.2};
  const RasterImage low = line_chart(x, {{"low", {0.25, 0.25, 0.25}}}, options);
  const RasterImage high = line_chart(x, {{"high", {0.75, 0.75, 0.75}}}, options);
  // The plot is far wider than the legend swatch (22 px), so rows with > 100 pixels are the curve.
  const std::vector<int> low_rows = rows_with(low, chart_colour(0), 100);
  const std::vector<int> high_rows = rows_with(high, chart_colour(0), 100);
  REQUIRE(!low_rows.empty());
  REQUIRE(!high_rows.empty());
  CHECK(high_rows.front() < low_rows.front());  // y grows upward
  const RasterImage gap = line_chart(x, {{"gap", {0.5, NAN, 0.5}}}, options);
  CHECK(rows_with(gap, chart_colour(0), 100).empty());  // two isolated points, no segment
  CHECK_THROWS_AS(line_chart(x, {{"short", {0.5}}}, options), InvalidInputException);
}
