// Image comparison for `glint compare` and the tests.
#pragma once
#include <glint/image.h>

namespace glint {

struct ImageDiff {
  double meanAbs = 0.0;       // mean absolute difference over all channels, in 8-bit levels
  int maxAbs = 0;             // largest channel difference, in levels
  double psnr = 0.0;          // dB over RGBA, +infinity for identical images
  double fractionOver = 0.0;  // fraction of pixels with any channel differing by more than the tolerance
  long pixelsOver = 0;
};

// Both images must have the same size (checked by the caller).
ImageDiff compareImages(const Image& a, const Image& b, int tolerance);

}  // namespace glint
