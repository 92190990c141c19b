// Simple PNG charts for reports (`rsym eval`): line charts (recall curves) and grouped bar
// charts (histograms), drawn with io/raster_image.h: axes with ticks and numeric labels, a
// light grid, a title, axis labels and a legend to the right of the plot.
#pragma once

#include <string>
#include <vector>

#include "io/raster_image.h"

namespace rsym {

// One named series: y values (NaN = no value: a gap in a line, no bar).
struct ChartSeries {
  std::string label;
  std::vector<double> values;
};

struct ChartOptions {
  int width = 960;   // pixels
  int height = 600;  // pixels
  std::string title;
  std::string x_label;
  std::string y_label;  // written above the y axis (the font has no vertical text)
  double y_min = 0.0;
  double y_max = 1.0;
  int y_ticks = 5;          // intervals between y tick labels
  double x_tick_step = 0;   // line charts: x tick spacing; 0 picks about 5 intervals
  int label_decimals = 2;   // digits after the point on tick labels
};

// The palette series are drawn in, in order (cycled after it runs out).
Rgb chart_colour(int series_index);

// Curves y = series[k].values[i] at x[i] (every series has x.size() values); x spans
// [x.front(), x.back()]. Throws InvalidInputException on mismatched sizes or an empty x.
RasterImage line_chart(const std::vector<double>& x, const std::vector<ChartSeries>& series,
                       const ChartOptions& options);

// Groups of bars: one group per category (categories[i] names group i under the x axis),
// inside each one bar per series (series[k].values[i]). Throws InvalidInputException on
// mismatched sizes.
RasterImage bar_chart(const std::vector<std::string>& categories, const std::vector<ChartSeries>& series,
                      const ChartOptions& options);

}  // namespace rsym
