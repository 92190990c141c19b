// A small software raster image for rsym's figures (`rsym render`, the recall plots of
// `rsym eval`): no GPU and no display, PNG output through Debian's libpng.
//
// Coordinates: pixel (x, y) is the unit square [x, x+1) x [y, y+1), x to the right, y DOWN
// (row 0 is the top row, as in the PNG). Continuous coordinates are in pixels, so the centre
// of pixel (x, y) is (x + 0.5, y + 0.5). Everything drawn outside the image is clipped.
//
// Primitives (all free functions on a RasterImage):
//   fill_rectangle, draw_rectangle_outline   axis-aligned boxes in whole pixels;
//   draw_line, draw_polyline                 anti-aliased strokes of any width (plots, axes);
//   draw_disc                                anti-aliased filled circles (markers);
//   draw_image                               pastes one image into another (panels);
//   draw_text, text_width                    a built-in 5x7 bitmap font (digits, upper- and
//                                            lower-case letters, common punctuation), scaled
//                                            by an integer factor;
//   draw_triangle                            z-buffered triangles with per-vertex colours
//                                            (Gouraud interpolation), for shaded meshes;
//   headlight_shade                          the Lambert factor of a light at the eye;
//   downsampled                              box-filter reduction (supersampling anti-aliasing);
//   write_png, read_png                      8-bit RGB PNG files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rsym {

// An 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(Rgb a, Rgb b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
  friend bool operator!=(Rgb a, Rgb b) { return !(a == b); }
};

// Linear blend (1 - t) a + t b, t clamped to [0, 1], rounded to the nearest byte.
Rgb mix(Rgb a, Rgb b, double t);

// A width x height RGB image, row-major, 3 bytes per pixel, top row first.
class RasterImage {
 public:
  RasterImage() = default;
  // width, height >= 1 (InvalidInputException otherwise); every pixel set to `background`.
  RasterImage(int width, int height, Rgb background = {255, 255, 255});

  int width() const { return width_; }
  int height() const { return height_; }
  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

  // (x, y) must be inside the image (unchecked, like std::vector::operator[]).
  Rgb pixel(int x, int y) const;
  void set_pixel(int x, int y, Rgb colour);
  // Does nothing outside the image; `coverage` in [0, 1] blends colour over the pixel.
  void blend_pixel(int x, int y, Rgb colour, double coverage);

  // The 3 * width * height bytes (r, g, b per pixel).
  const std::vector<std::uint8_t>& bytes() const { return rgb_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> rgb_;
};

// ---- 2D primitives ----------------------------------------------------------------------------

// Fills the pixels x in [x0, x1), y in [y0, y1) (clipped; empty if x1 <= x0 or y1 <= y0).
void fill_rectangle(RasterImage& image, int x0, int y0, int x1, int y1, Rgb colour);

// A frame `thickness` pixels wide just inside the box [x0, x1) x [y0, y1).
void draw_rectangle_outline(RasterImage& image, int x0, int y0, int x1, int y1, Rgb colour,
                            int thickness = 1);

// An anti-aliased straight stroke from (x0, y0) to (x1, y1) (pixel coordinates, see above),
// `width` pixels wide (> 0), with round caps; pixel coverage is estimated from the distance of
// the pixel centre to the segment, so strokes thinner than a pixel fade instead of breaking.
void draw_line(RasterImage& image, double x0, double y0, double x1, double y1, Rgb colour,
               double width = 1.0);

// Consecutive points joined by draw_line (xs.size() == ys.size(); fewer than 2 points: nothing).
void draw_polyline(RasterImage& image, const std::vector<double>& xs, const std::vector<double>& ys,
                   Rgb colour, double width = 1.0);

// An anti-aliased filled disc of `radius` pixels centred at (cx, cy).
void draw_disc(RasterImage& image, double cx, double cy, double radius, Rgb colour);

// Copies `source` with its top-left pixel at (x, y) of `image` (clipped).
void draw_image(RasterImage& image, const RasterImage& source, int x, int y);

// ---- text -------------------------------------------------------------------------------------

// The built-in font: glyphs 5 x 7 font pixels (g, j, p, q, y and ',' descend 2 more), advance 6,
// so a string is 6 * scale * size pixels wide and kTextHeight * scale tall (descenders excluded).
// Characters: 0-9, A-Z, a-z, space and  - + = . , : ; ( ) [ ] / _ % < > ' ! ? # * |
// Any other character is drawn as '?'.
constexpr int kGlyphAdvance = 6;
constexpr int kTextHeight = 7;

// Width in pixels of `text` drawn at `scale` (>= 1); 0 for an empty string.
int text_width(const std::string& text, int scale = 1);

// Draws `text` with its top-left corner (the top of the capitals) at pixel (x, y), every font
// pixel a scale x scale block. Returns the x just after the last glyph.
int draw_text(RasterImage& image, int x, int y, const std::string& text, Rgb colour, int scale = 1);

// ---- shaded triangles -------------------------------------------------------------------------

// Per-pixel depth for draw_triangle: smaller is nearer. Starts at +infinity everywhere.
class DepthBuffer {
 public:
  DepthBuffer() = default;
  DepthBuffer(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  // (x, y) inside the buffer (unchecked).
  float depth(int x, int y) const { return depth_[static_cast<std::size_t>(y) * width_ + x]; }
  float& depth(int x, int y) { return depth_[static_cast<std::size_t>(y) * width_ + x]; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<float> depth_;
};

// A triangle corner in image space: position in pixels, depth (smaller = nearer, any units
// consistent across the picture) and colour components in [0, 255] (already shaded).
struct RasterVertex {
  double x = 0, y = 0, depth = 0;
  double r = 0, g = 0, b = 0;
};

// Fills the pixels whose centres lie inside the triangle (either orientation; edges shared by
// two triangles are not left open), and nearer than what `depth` holds, with the colour
// interpolated linearly (barycentric, in image space) from the corners; updates `depth`.
// `depth` must have the image's size.
void draw_triangle(RasterImage& image, DepthBuffer& depth, const RasterVertex& a, const RasterVertex& b,
                   const RasterVertex& c);

// Brightness factor of a surface lit by a light at the eye ("headlight"): ambient + (1 -
// ambient) |cos theta|, theta the angle between the unit normal and the unit direction to the
// eye. |cos| lights both sides, so the inside of an open surface is not black.
double headlight_shade(double normal_dot_view, double ambient = 0.25);

// The image reduced by an integer `factor` (>= 1): each output pixel is the mean of a
// factor x factor block (pixels beyond a partial last block are dropped). Rendering at factor
// times the size and reducing anti-aliases edges.
RasterImage downsampled(const RasterImage& image, int factor);

// ---- PNG --------------------------------------------------------------------------------------

// Writes an 8-bit RGB PNG (maximum zlib compression) to a temporary (io/output_file.h) and renames it to PATH, so an
// incomplete PNG never appears under PATH. Throws OutputException (message "PATH: problem").
void write_png(const std::string& path, const RasterImage& image);

// Reads any PNG libpng understands, converted to 8-bit RGB (alpha dropped, palette and grey
// expanded). Throws InvalidInputException (message "PATH: problem").
RasterImage read_png(const std::string& path);

}  // namespace rsym
