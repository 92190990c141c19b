#include "io/charts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "kernels/errors.h"

namespace rsym {
namespace {

constexpr int kTextScale = 2;  // 12 x 14 pixel glyphs: readable at report size
constexpr Rgb kBlack{0, 0, 0};
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kAxis{60, 60, 60};

std::string format_number(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// The plot rectangle and the value -> pixel maps shared by both chart kinds.
struct Frame {
  RasterImage image;
  int left = 0, right = 0, top = 0, bottom = 0;
  double y_min = 0, y_max = 1;
  double y_pixel(double y) const {
    return bottom - (std::clamp(y, y_min, y_max) - y_min) / (y_max - y_min) * (bottom - top);
  }
};

// Title, y label, y grid and ticks, the axes, and the legend; leaves the x axis ticks to the
// caller.
Frame draw_frame(const std::vector<ChartSeries>& series, const ChartOptions& options) {
  if (options.width < 200 || options.height < 150)
    throw InvalidInputException("chart: image of " + std::to_string(options.width) + " x " +
                                std::to_string(options.height) + " pixels is too small");
  if (!(options.y_max > options.y_min)) throw InvalidInputException("chart: y_max must exceed y_min");
  Frame frame{RasterImage(options.width, options.height)};
  frame.y_min = options.y_min;
  frame.y_max = options.y_max;
  const int y_ticks = std::max(1, options.y_ticks);
  int tick_label_width = 0;
  for (int k = 0; k <= y_ticks; ++k)
    tick_label_width = std::max(tick_label_width, text_width(format_number(options.y_min + (options.y_max - options.y_min) * k / y_ticks, options.label_decimals), kTextScale));
  int legend_width = 0;
  for (const ChartSeries& s : series) legend_width = std::max(legend_width, text_width(s.label, kTextScale));
  legend_width = legend_width > 0 ? legend_width + 60 : 0;

  const int line_height = kTextHeight * kTextScale;
  frame.left = 16 + tick_label_width + 10;
  frame.right = options.width - 20 - legend_width;
  frame.top = 16 + 2 * line_height + 24;
  frame.bottom = options.height - 16 - 2 * line_height - 16;
  if (frame.right - frame.left < 50 || frame.bottom - frame.top < 50)
    throw InvalidInputException("chart: labels leave no room for the plot at this image size");
  RasterImage& image = frame.image;

  draw_text(image, (options.width - text_width(options.title, kTextScale)) / 2, 12, options.title, kBlack, kTextScale);
  draw_text(image, 16, frame.top - line_height - 10, options.y_label, kBlack, kTextScale);
  for (int k = 0; k <= y_ticks; ++k) {
    const double value = options.y_min + (options.y_max - options.y_min) * k / y_ticks;
    const int y = static_cast<int>(std::lround(frame.y_pixel(value)));
    if (k > 0) draw_line(image, frame.left, y + 0.5, frame.right, y + 0.5, kGrid, 1.0);
    draw_line(image, frame.left - 6, y + 0.5, frame.left, y + 0.5, kAxis, 1.0);
    const std::string label = format_number(value, options.label_decimals);
    draw_text(image, frame.left - 10 - text_width(label, kTextScale), y - line_height / 2, label, kBlack, kTextScale);
  }
  draw_text(image, (frame.left + frame.right - text_width(options.x_label, kTextScale)) / 2,
            options.height - 16 - line_height, options.x_label, kBlack, kTextScale);

  for (std::size_t k = 0; k < series.size(); ++k) {
    const int x = frame.right + 30;
    const int y = frame.top + static_cast<int>(k) * (line_height + 12);
    fill_rectangle(image, x, y + line_height / 2 - 2, x + 22, y + line_height / 2 + 3, chart_colour(static_cast<int>(k)));
    draw_text(image, x + 30, y, series[k].label, kBlack, kTextScale);
  }
  return frame;
}

void draw_axes(Frame& frame) {
  draw_line(frame.image, frame.left + 0.5, frame.top, frame.left + 0.5, frame.bottom + 0.5, kAxis, 1.5);
  draw_line(frame.image, frame.left, frame.bottom + 0.5, frame.right, frame.bottom + 0.5, kAxis, 1.5);
}

}  // namespace

Rgb chart_colour(int series_index) {
  // Tableau-like qualitative palette: distinguishable, and still apart in greyscale print.
  static constexpr std::array<Rgb, 8> palette = {{{31, 119, 180}, {214, 39, 40}, {44, 160, 44}, {255, 127, 14},
                                                  {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {23, 190, 207}}};
  return palette[static_cast<std::size_t>(series_index) % palette.size()];
}

RasterImage line_chart(const std::vector<double>& x, const std::vector<ChartSeries>& series,
                       const ChartOptions& options) {
  if (x.size() < 2 || !(x.back() > x.front())) throw InvalidInputException("line chart: needs increasing x values");
  for (const ChartSeries& s : series)
    if (s.values.size() != x.size())
      throw InvalidInputException("line chart: series '" + s.label + "' has " + std::to_string(s.values.size()) +
                                  " values for " + std::to_string(x.size()) + " x values");
  Frame frame = draw_frame(series, options);
  const double x0 = x.front(), x1 = x.back();
  const auto x_pixel = [&](double value) { return frame.left + (value - x0) / (x1 - x0) * (frame.right - frame.left); };
  double step = options.x_tick_step;
  if (!(step > 0)) step = std::pow(10.0, std::floor(std::log10((x1 - x0) / 5)));
  for (int k = 0; x0 + k * step <= x1 + 1e-9 * (x1 - x0); ++k) {
    const double value = x0 + k * step;
    const double px = std::round(x_pixel(value)) + 0.5;
    if (k > 0) draw_line(frame.image, px, frame.top, px, frame.bottom, kGrid, 1.0);
    draw_line(frame.image, px, frame.bottom, px, frame.bottom + 6, kAxis, 1.0);
    const std::string label = format_number(value, options.label_decimals);
    draw_text(frame.image, static_cast<int>(px) - text_width(label, kTextScale) / 2, frame.bottom + 10, label, kBlack,
              kTextScale);
  }
  draw_axes(frame);
  for (std::size_t k = 0; k < series.size(); ++k) {
    // NaN splits the curve into runs drawn separately.
    std::vector<double> xs, ys;
    const auto flush = [&] {
      draw_polyline(frame.image, xs, ys, chart_colour(static_cast<int>(k)), 2.5);
      xs.clear();
      ys.clear();
    };
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (std::isnan(series[k].values[i])) {
        flush();
        continue;
      }
      xs.push_back(x_pixel(x[i]));
      ys.push_back(frame.y_pixel(series[k].values[i]));
    }
    flush();
  }
  return std::move(frame.image);
}

RasterImage bar_chart(const std::vector<std::string>& categories, const std::vector<ChartSeries>& series,
                      const ChartOptions& options) {
  if (categories.empty()) throw InvalidInputException("bar chart: no categories");
  for (const ChartSeries& s : series)
    if (s.values.size() != categories.size())
      throw InvalidInputException("bar chart: series '" + s.label + "' has " + std::to_string(s.values.size()) +
                                  " values for " + std::to_string(categories.size()) + " categories");
  Frame frame = draw_frame(series, options);
  const double group_width = double(frame.right - frame.left) / categories.size();
  const double bar_width = 0.8 * group_width / std::max<std::size_t>(1, series.size());
  for (std::size_t c = 0; c < categories.size(); ++c) {
    const double group_left = frame.left + c * group_width + 0.1 * group_width;
    for (std::size_t k = 0; k < series.size(); ++k) {
      const double value = series[k].values[c];
      if (std::isnan(value)) continue;
      const int x0 = static_cast<int>(std::lround(group_left + k * bar_width));
      const int x1 = static_cast<int>(std::lround(group_left + (k + 1) * bar_width)) - 1;
      fill_rectangle(frame.image, x0, static_cast<int>(std::lround(frame.y_pixel(value))), x1, frame.bottom,
                     chart_colour(static_cast<int>(k)));
    }
    const int centre = static_cast<int>(std::lround(frame.left + (c + 0.5) * group_width));
    draw_text(frame.image, centre - text_width(categories[c], kTextScale) / 2, frame.bottom + 10, categories[c], kBlack,
              kTextScale);
  }
  draw_axes(frame);
  return std::move(frame.image);
}

}  // namespace rsym
