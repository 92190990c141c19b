#include "io/raster_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include <png.h>

#include "io/output_file.h"
#include "kernels/errors.h"

namespace rsym {
namespace {

std::uint8_t to_byte(double value) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
}

// ---- the built-in font ------------------------------------------------------------------------
// Drawn for rsym: 5 columns, 7 rows above the baseline plus 2 descender rows; '#' is ink.

struct Glyph {
  char character;
  std::array<const char*, 9> rows;  // nullptr rows are empty
};

constexpr int kGlyphColumns = 5;

// clang-format off
const Glyph kGlyphs[] = {
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {'b', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "####."}},
    {'c', {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."}},
    {'d', {"....#", "....#", ".##.#", "#..##", "#...#", "#...#", ".####"}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
    {'g', {".....", ".....", ".####", "#...#", "#...#", ".####", "....#", "#...#", ".###."}},
    {'h', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"}},
    {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {'p', {".....", ".....", "####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'q', {".....", ".....", ".####", "#...#", "#...#", ".####", "....#", "....#", "....#"}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {'s', {".....", ".....", ".####", "#....", ".###.", "....#", "####."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {'y', {".....", ".....", "#...#", "#...#", "#...#", ".####", "....#", "#...#", ".###."}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".....", ".##..", ".##..", "..#..", ".#..."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {';', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "..#..", ".#..."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'[', {".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."}},
    {']', {".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'<', {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."}},
    {'>', {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."}},
    {'\'', {"..#..", "..#..", ".#...", ".....", ".....", ".....", "....."}},
    {'!', {"..#..", "..#..", "..#..", "..#..", "..#..", ".....", "..#.."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
    {'#', {".#.#.", ".#.#.", "#####", ".#.#.", "#####", ".#.#.", ".#.#."}},
    {'*', {".....", "#.#.#", ".###.", "#####", ".###.", "#.#.#", "....."}},
    {'|', {"..#..", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
};
// clang-format on

const Glyph& glyph_of(char c) {
  static const std::array<const Glyph*, 128> table = [] {
    std::array<const Glyph*, 128> t{};
    for (const Glyph& g : kGlyphs) t[static_cast<unsigned char>(g.character)] = &g;
    return t;
  }();
  const unsigned char index = static_cast<unsigned char>(c);
  if (index < 128 && table[index]) return *table[index];
  return *table['?'];
}

}  // namespace

Rgb mix(Rgb a, Rgb b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return {to_byte((1 - t) * a.r + t * b.r), to_byte((1 - t) * a.g + t * b.g),
          to_byte((1 - t) * a.b + t * b.b)};
}

RasterImage::RasterImage(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width < 1 || height < 1)
    throw InvalidInputException("image size " + std::to_string(width) + " x " + std::to_string(height) +
                                " is not positive");
  rgb_.resize(3 * static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Rgb RasterImage::pixel(int x, int y) const {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void RasterImage::set_pixel(int x, int y, Rgb colour) {
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * width_ + x);
  rgb_[i] = colour.r;
  rgb_[i + 1] = colour.g;
  rgb_[i + 2] = colour.b;
}

void RasterImage::blend_pixel(int x, int y, Rgb colour, double coverage) {
  if (!contains(x, y) || coverage <= 0) return;
  set_pixel(x, y, coverage >= 1 ? colour : mix(pixel(x, y), colour, coverage));
}

void fill_rectangle(RasterImage& image, int x0, int y0, int x1, int y1, Rgb colour) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width());
  y1 = std::min(y1, image.height());
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) image.set_pixel(x, y, colour);
}

void draw_rectangle_outline(RasterImage& image, int x0, int y0, int x1, int y1, Rgb colour, int thickness) {
  fill_rectangle(image, x0, y0, x1, y0 + thickness, colour);
  fill_rectangle(image, x0, y1 - thickness, x1, y1, colour);
  fill_rectangle(image, x0, y0, x0 + thickness, y1, colour);
  fill_rectangle(image, x1 - thickness, y0, x1, y1, colour);
}

void draw_line(RasterImage& image, double x0, double y0, double x1, double y1, Rgb colour, double width) {
  const double half = std::max(width, 1e-3) / 2;
  // Pixels whose centre is within half + 0.5 of the segment are touched; the coverage ramps
  // from 1 (distance <= half - 0.5) to 0 (distance >= half + 0.5).
  const double reach = half + 0.5;
  const int xa = static_cast<int>(std::floor(std::min(x0, x1) - reach));
  const int xb = static_cast<int>(std::ceil(std::max(x0, x1) + reach));
  const int ya = static_cast<int>(std::floor(std::min(y0, y1) - reach));
  const int yb = static_cast<int>(std::ceil(std::max(y0, y1) + reach));
  const double dx = x1 - x0, dy = y1 - y0, length2 = dx * dx + dy * dy;
  // A stroke thinner than one pixel covers at most `width` of a pixel.
  const double peak = std::min(1.0, 2 * half);
  for (int y = std::max(ya, 0); y <= std::min(yb, image.height() - 1); ++y) {
    for (int x = std::max(xa, 0); x <= std::min(xb, image.width() - 1); ++x) {
      const double px = x + 0.5 - x0, py = y + 0.5 - y0;
      const double t = length2 > 0 ? std::clamp((px * dx + py * dy) / length2, 0.0, 1.0) : 0.0;
      const double distance = std::hypot(px - t * dx, py - t * dy);
      const double coverage = std::clamp(std::max(half, 0.5) + 0.5 - distance, 0.0, 1.0) * peak;
      image.blend_pixel(x, y, colour, coverage);
    }
  }
}

void draw_polyline(RasterImage& image, const std::vector<double>& xs, const std::vector<double>& ys,
                   Rgb colour, double width) {
  const std::size_t n = std::min(xs.size(), ys.size());
  for (std::size_t i = 1; i < n; ++i) draw_line(image, xs[i - 1], ys[i - 1], xs[i], ys[i], colour, width);
}

void draw_disc(RasterImage& image, double cx, double cy, double radius, Rgb colour) {
  const int xa = static_cast<int>(std::floor(cx - radius - 1)), xb = static_cast<int>(std::ceil(cx + radius + 1));
  const int ya = static_cast<int>(std::floor(cy - radius - 1)), yb = static_cast<int>(std::ceil(cy + radius + 1));
  for (int y = std::max(ya, 0); y <= std::min(yb, image.height() - 1); ++y)
    for (int x = std::max(xa, 0); x <= std::min(xb, image.width() - 1); ++x) {
      const double distance = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      image.blend_pixel(x, y, colour, std::clamp(radius + 0.5 - distance, 0.0, 1.0));
    }
}

void draw_image(RasterImage& image, const RasterImage& source, int x, int y) {
  for (int sy = 0; sy < source.height(); ++sy)
    for (int sx = 0; sx < source.width(); ++sx)
      if (image.contains(x + sx, y + sy)) image.set_pixel(x + sx, y + sy, source.pixel(sx, sy));
}

int text_width(const std::string& text, int scale) {
  if (text.empty()) return 0;
  // The spacing column after the last glyph is not part of the text.
  return (kGlyphAdvance * static_cast<int>(text.size()) - (kGlyphAdvance - kGlyphColumns)) * std::max(scale, 1);
}

int draw_text(RasterImage& image, int x, int y, const std::string& text, Rgb colour, int scale) {
  scale = std::max(scale, 1);
  for (char c : text) {
    const Glyph& glyph = glyph_of(c);
    for (int row = 0; row < static_cast<int>(glyph.rows.size()); ++row) {
      const char* bits = glyph.rows[row];
      if (!bits) break;
      for (int column = 0; column < kGlyphColumns; ++column)
        if (bits[column] == '#')
          fill_rectangle(image, x + column * scale, y + row * scale, x + (column + 1) * scale,
                         y + (row + 1) * scale, colour);
    }
    x += kGlyphAdvance * scale;
  }
  return x;
}

DepthBuffer::DepthBuffer(int width, int height)
    : width_(width), height_(height),
      depth_(static_cast<std::size_t>(std::max(width, 0)) * std::max(height, 0),
             std::numeric_limits<float>::infinity()) {}

void draw_triangle(RasterImage& image, DepthBuffer& depth, const RasterVertex& a, const RasterVertex& b,
                   const RasterVertex& c) {
  // Twice the signed area; degenerate (zero-area) triangles cover no pixel centre reliably.
  const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(std::abs(area) > 1e-12)) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
  const int x1 = std::min(image.width() - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
  const int y1 = std::min(image.height() - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
  const double inverse = 1.0 / area;
  // A small tolerance (in units of area) keeps pixel centres exactly on a shared edge inside
  // both triangles; the depth test then picks one, so no crack appears.
  const double tolerance = -1e-9;
  for (int y = y0; y <= y1; ++y) {
    const double py = y + 0.5;
    for (int x = x0; x <= x1; ++x) {
      const double px = x + 0.5;
      // Barycentric weights of a, b, c (normalised edge functions; positive inside for both
      // orientations because of the division by the signed area).
      const double wa = ((b.x - px) * (c.y - py) - (b.y - py) * (c.x - px)) * inverse;
      const double wb = ((c.x - px) * (a.y - py) - (c.y - py) * (a.x - px)) * inverse;
      const double wc = 1.0 - wa - wb;
      if (wa < tolerance || wb < tolerance || wc < tolerance) continue;
      const float z = static_cast<float>(wa * a.depth + wb * b.depth + wc * c.depth);
      float& stored = depth.depth(x, y);
      if (!(z < stored)) continue;
      stored = z;
      image.set_pixel(x, y, {to_byte(wa * a.r + wb * b.r + wc * c.r), to_byte(wa * a.g + wb * b.g + wc * c.g),
                             to_byte(wa * a.b + wb * b.b + wc * c.b)});
    }
  }
}

double headlight_shade(double normal_dot_view, double ambient) {
  return ambient + (1 - ambient) * std::min(1.0, std::abs(normal_dot_view));
}

RasterImage downsampled(const RasterImage& image, int factor) {
  factor = std::max(factor, 1);
  const int width = std::max(1, image.width() / factor), height = std::max(1, image.height() / factor);
  RasterImage out(width, height);
  const double count = double(factor) * factor;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double sum[3] = {0, 0, 0};
      for (int dy = 0; dy < factor; ++dy)
        for (int dx = 0; dx < factor; ++dx) {
          const int sx = std::min(x * factor + dx, image.width() - 1);
          const int sy = std::min(y * factor + dy, image.height() - 1);
          const Rgb p = image.pixel(sx, sy);
          sum[0] += p.r;
          sum[1] += p.g;
          sum[2] += p.b;
        }
      out.set_pixel(x, y, {to_byte(sum[0] / count), to_byte(sum[1] / count), to_byte(sum[2] / count)});
    }
  return out;
}

// libpng's simplified API (png_image, libpng >= 1.6) reports errors through return values and
// png_image::message, so no setjmp/longjmp crosses C++ frames.
void write_png(const std::string& path, const RasterImage& image) {
  if (image.width() < 1 || image.height() < 1) throw OutputException(path + ": empty image");
  TemporaryOutput temporary(path);
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width());
  png.height = static_cast<png_uint_32>(image.height());
  png.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&png, temporary.path().c_str(), /*convert_to_8bit=*/0, image.bytes().data(),
                                         /*row_stride=*/3 * image.width(), /*colormap=*/nullptr);
  if (!ok) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw OutputException(path + ": cannot write PNG (" + reason + ")");
  }
  temporary.commit();
}

RasterImage read_png(const std::string& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InvalidInputException(path + ": cannot read PNG (" + reason + ")");
  }
  png.format = PNG_FORMAT_RGB;
  if (png.width < 1 || png.height < 1 || png.width > 1u << 15 || png.height > 1u << 15) {
    png_image_free(&png);
    throw InvalidInputException(path + ": PNG size out of range");
  }
  std::vector<std::uint8_t> bytes(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, /*background=*/nullptr, bytes.data(), /*row_stride=*/0, /*colormap=*/nullptr)) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw InvalidInputException(path + ": cannot decode PNG (" + reason + ")");
  }
  RasterImage image(static_cast<int>(png.width), static_cast<int>(png.height));
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      const std::size_t i = 3 * (static_cast<std::size_t>(y) * image.width() + x);
      image.set_pixel(x, y, {bytes[i], bytes[i + 1], bytes[i + 2]});
    }
  return image;
}

}  // namespace rsym
