#include <glint/compare.h>
#include <glint/error.h>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace glint {

ImageDiff compareImages(const Image& a, const Image& b, int tolerance) {
  GLINT_CHECK(a.width == b.width && a.height == b.height);
  ImageDiff d;
  const std::size_t pixels = std::size_t(a.width) * std::size_t(a.height);
  double sumAbs = 0.0, sumSq = 0.0;
  for (std::size_t i = 0; i < pixels; ++i) {
    int worst = 0;
    for (int c = 0; c < 4; ++c) {
      int diff = std::abs(int(a.rgba[i * 4 + std::size_t(c)]) - int(b.rgba[i * 4 + std::size_t(c)]));
      sumAbs += diff;
      sumSq += double(diff) * diff;
      worst = std::max(worst, diff);
    }
    d.maxAbs = std::max(d.maxAbs, worst);
    if (worst > tolerance) ++d.pixelsOver;
  }
  const double n = double(pixels) * 4.0;
  d.meanAbs = sumAbs / n;
  double mse = sumSq / n;
  d.psnr = mse == 0.0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / mse);
  d.fractionOver = double(d.pixelsOver) / double(pixels);
  return d;
}

}  // namespace glint
