// The software rasterizer behind `rsym render`: exact pixel coverage of triangles and boxes,
// the depth test, Gouraud colours, strokes, the bitmap font, and PNG round trips with the
// atomic-write contract (no partial file on failure).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/raster_image.h"
#include "kernels/errors.h"
#include "tests/support/image_checks.h"
#include "tests/support/run_command.h"

using namespace rsym;
using rsym::testing::count_pixels;
namespace fs = std::filesystem;

namespace {

const Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0}, kRed{255, 0, 0}, kBlue{0, 0, 255};

RasterVertex corner(double x, double y, double depth, Rgb colour) {
  return {x, y, depth, double(colour.r), double(colour.g), double(colour.b)};
}

}  // namespace

TEST_CASE("a triangle covers exactly the pixels whose centres are inside it", "[io][raster]") {
  RasterImage image(20, 20, kWhite);
  DepthBuffer depth(20, 20);
  // Right triangle with legs 10 along the axes from (2, 2): centres (x+0.5, y+0.5) with
  // x, y >= 2 and (x + 0.5 - 2) + (y + 0.5 - 2) <= 10 -> i + j <= 9 for i = x-2, j = y-2.
  draw_triangle(image, depth, corner(2, 2, 1, kRed), corner(12, 2, 1, kRed), corner(2, 12, 1, kRed));
  int expected = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 20; ++x) {
      const bool inside = x >= 2 && y >= 2 && (x - 2) + (y - 2) <= 9;
      expected += inside;
      INFO("pixel " << x << ", " << y);
      CHECK((image.pixel(x, y) == kRed) == inside);
    }
  CHECK(count_pixels(image, kRed) == expected);
  CHECK(expected == 55);  // 10 + 9 + ... + 1
  CHECK(depth.depth(3, 3) == 1.0f);
  CHECK(std::isinf(depth.depth(15, 15)));
}

TEST_CASE("two triangles sharing a diagonal fill a square without cracks or overlap gaps", "[io][raster]") {
  RasterImage image(16, 16, kWhite);
  DepthBuffer depth(16, 16);
  // The diagonal passes exactly through pixel centres (x + 0.5 = y + 0.5): they must be filled.
  draw_triangle(image, depth, corner(0, 0, 1, kRed), corner(16, 0, 1, kRed), corner(16, 16, 1, kRed));
  draw_triangle(image, depth, corner(0, 0, 1, kBlue), corner(16, 16, 1, kBlue), corner(0, 16, 1, kBlue));
  CHECK(count_pixels(image, kWhite) == 0);
  CHECK(count_pixels(image, kRed) + count_pixels(image, kBlue) == 256);
}

TEST_CASE("the depth test keeps the nearer triangle whatever the drawing order", "[io][raster]") {
  for (bool near_first : {true, false}) {
    RasterImage image(10, 10, kWhite);
    DepthBuffer depth(10, 10);
    const auto near = [&] {
      draw_triangle(image, depth, corner(0, 0, 1, kRed), corner(10, 0, 1, kRed), corner(0, 10, 1, kRed));
    };
    const auto far = [&] {
      draw_triangle(image, depth, corner(0, 0, 5, kBlue), corner(10, 0, 5, kBlue), corner(0, 10, 5, kBlue));
    };
    if (near_first) { near(); far(); } else { far(); near(); }
    CHECK(image.pixel(2, 2) == kRed);
    CHECK(count_pixels(image, kBlue) == 0);
  }
}

TEST_CASE("corner colours are interpolated linearly across the triangle", "[io][raster]") {
  RasterImage image(101, 4, kWhite);
  DepthBuffer depth(101, 4);
  // A wide band from x = 0 (black) to x = 100 (white): the pixel at centre x+0.5 is x+0.5 % grey.
  draw_triangle(image, depth, corner(0, -10, 0, kBlack), corner(100, -10, 0, kWhite), corner(0, 50, 0, kBlack));
  draw_triangle(image, depth, corner(100, -10, 0, kWhite), corner(100, 50, 0, kWhite), corner(0, 50, 0, kBlack));
  for (int x : {0, 25, 50, 99}) {
    INFO("x " << x);
    CHECK(std::abs(image.pixel(x, 1).r - 2.55 * (x + 0.5)) <= 1.0);
  }
}

TEST_CASE("headlight shading: brightest facing the eye, ambient edge-on, both sides lit", "[io][raster]") {
  CHECK(headlight_shade(1.0, 0.25) == Approx(1.0));
  CHECK(headlight_shade(0.0, 0.25) == Approx(0.25));
  CHECK(headlight_shade(-0.5, 0.25) == Approx(0.625));
}

TEST_CASE("rectangles, outlines, lines and discs", "[io][raster]") {
  RasterImage image(40, 30, kWhite);
  fill_rectangle(image, 5, 6, 15, 10, kRed);  // 10 x 4
  CHECK(count_pixels(image, kRed) == 40);
  fill_rectangle(image, 35, 25, 100, 100, kBlue);  // clipped to 5 x 5
  CHECK(count_pixels(image, kBlue) == 25);
  draw_rectangle_outline(image, 0, 0, 40, 30, kBlack);
  CHECK(count_pixels(image, kBlack) == 2 * 40 + 2 * 28);

  RasterImage line_image(50, 20, kWhite);
  draw_line(line_image, 5, 10.5, 45, 10.5, kBlack, 3.0);  // horizontal, centred on row 10
  for (int x = 6; x < 44; ++x) {
    INFO("x " << x);
    CHECK(line_image.pixel(x, 10) == kBlack);
    CHECK(line_image.pixel(x, 9) == kBlack);   // distance 1 <= half - 0.5
    CHECK(line_image.pixel(x, 12) != kBlack);  // distance 2: half coverage at most
    CHECK(line_image.pixel(x, 14) == kWhite);
  }
  CHECK(line_image.pixel(48, 10) == kWhite);

  RasterImage disc_image(30, 30, kWhite);
  draw_disc(disc_image, 15, 15, 5, kRed);
  CHECK(disc_image.pixel(14, 14) == kRed);
  CHECK(disc_image.pixel(2, 2) == kWhite);
  // Area of full pixels close to pi r^2 (edge pixels are blended, not counted).
  const int full = count_pixels(disc_image, kRed);
  CHECK(full > 0.8 * M_PI * 16);
  CHECK(full < M_PI * 36);
}

TEST_CASE("the bitmap font draws known glyph shapes at integer scales", "[io][raster]") {
  CHECK(text_width("", 2) == 0);
  CHECK(text_width("1", 1) == 5);
  CHECK(text_width("10", 3) == 3 * 11);
  RasterImage image(40, 20, kWhite);
  const int end = draw_text(image, 1, 1, "1-", kBlack, 2);
  CHECK(end == 1 + 2 * kGlyphAdvance * 2);
  // '1' has its stem in column 2, all 7 rows: font pixel (2, r) -> image block at x = 1 + 4.
  for (int row = 0; row < 7; ++row) CHECK(image.pixel(1 + 2 * 2, 1 + 2 * row) == kBlack);
  // '-' is one row (row 3) of 5 font pixels.
  const int dash_x = 1 + kGlyphAdvance * 2;
  for (int column = 0; column < 5; ++column) {
    CHECK(image.pixel(dash_x + 2 * column, 1 + 2 * 3) == kBlack);
    CHECK(image.pixel(dash_x + 2 * column, 1 + 2 * 2) == kWhite);
  }
  // Unknown characters are drawn as '?', not skipped.
  RasterImage unknown(10, 10, kWhite), question(10, 10, kWhite);
  draw_text(unknown, 0, 0, "\x01", kBlack);
  draw_text(question, 0, 0, "?", kBlack);
  CHECK(unknown.bytes() == question.bytes());
  CHECK(count_pixels(question, kBlack) > 0);
}

TEST_CASE("draw_image pastes a panel, clipped at the border", "[io][raster]") {
  RasterImage image(10, 10, kWhite), panel(4, 3, kRed);
  draw_image(image, panel, 8, 1);  // only 2 x 3 of it fits
  CHECK(count_pixels(image, kRed) == 6);
  CHECK(image.pixel(8, 1) == kRed);
  CHECK(image.pixel(9, 3) == kRed);
  CHECK(image.pixel(9, 4) == kWhite);
  CHECK(image.pixel(7, 1) == kWhite);
}

TEST_CASE("downsampling averages blocks", "[io][raster]") {
  RasterImage image(4, 2, kWhite);
  image.set_pixel(0, 0, kBlack);
  image.set_pixel(1, 1, kBlack);
  const RasterImage small = downsampled(image, 2);
  REQUIRE(small.width() == 2);
  REQUIRE(small.height() == 1);
  CHECK(small.pixel(0, 0) == Rgb{128, 128, 128});  // 2 of 4 black: 127.5 rounds up
  CHECK(small.pixel(1, 0) == kWhite);
}

TEST_CASE("PNG round trip is exact and written atomically", "[io][raster][png]") {
  const fs::path dir = rsym::testing::fresh_directory("raster-png");
  RasterImage image(7, 5, kWhite);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 7; ++x) image.set_pixel(x, y, {std::uint8_t(30 * x), std::uint8_t(50 * y), 77});
  const fs::path path = dir / "round.png";
  write_png(path.string(), image);
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  const RasterImage back = read_png(path.string());
  REQUIRE(back.width() == 7);
  REQUIRE(back.height() == 5);
  CHECK(back.bytes() == image.bytes());

  // An unwritable destination: OutputException naming the path, nothing left behind.
  const fs::path bad = dir / "no-such-dir" / "x.png";
  CHECK_THROWS_AS(write_png(bad.string(), image), OutputException);
  try {
    write_png(bad.string(), image);
  } catch (const OutputException& e) {
    CHECK(std::string(e.what()).find(bad.string()) != std::string::npos);
  }
  CHECK_FALSE(fs::exists(bad));

  // Not a PNG: InvalidInputException naming the file.
  const fs::path text = dir / "text.png";
  std::ofstream(text) << "not a png\n";
  CHECK_THROWS_AS(read_png(text.string()), InvalidInputException);
  CHECK_THROWS_AS(read_png((dir / "missing.png").string()), InvalidInputException);
  CHECK_THROWS_AS(RasterImage(0, 3), InvalidInputException);
}
