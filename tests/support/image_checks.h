// Pixel counts of rendered images for the raster and renderer tests.
#pragma once

#include "io/raster_image.h"

namespace rsym::testing {

// How many pixels of `image` are exactly `colour`.
inline int count_pixels(const RasterImage& image, Rgb colour) {
  int n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += image.pixel(x, y) == colour;
  return n;
}

}  // namespace rsym::testing
