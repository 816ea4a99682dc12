#include "ImageCompare.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "fathom/core/Error.h"

namespace fathom {
namespace {

std::vector<double> luminance(const Image& image) {
  std::vector<double> values(size_t(image.width) * size_t(image.height));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.pixel(x, y);
      // Rec. 601 luma of the color as seen over black (alpha weights it).
      values[size_t(y) * size_t(image.width) + size_t(x)] = (0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]) * p[3] / 255.0;
    }
  return values;
}

}  // namespace

ImageDifference compareImages(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height)
    throw ParameterError("cannot compare a " + std::to_string(a.width) + "x" + std::to_string(a.height) + " image with a " +
                         std::to_string(b.width) + "x" + std::to_string(b.height) + " one");
  ImageDifference difference;
  double total = 0;
  for (size_t index = 0; index < a.rgba.size(); ++index) {
    int delta = std::abs(int(a.rgba[index]) - int(b.rgba[index]));
    difference.maxChannelDifference = std::max(difference.maxChannelDifference, delta);
    total += delta;
  }
  difference.meanAbsoluteDifference = a.rgba.empty() ? 0 : total / double(a.rgba.size());

  // SSIM (Wang et al. 2004) with the usual constants, averaged over 8x8 windows every 4 pixels.
  std::vector<double> la = luminance(a), lb = luminance(b);
  constexpr double c1 = (0.01 * 255) * (0.01 * 255), c2 = (0.03 * 255) * (0.03 * 255);
  int window = std::min({8, a.width, a.height});
  double sum = 0;
  int count = 0;
  for (int y0 = 0; y0 + window <= a.height; y0 += std::max(1, window / 2))
    for (int x0 = 0; x0 + window <= a.width; x0 += std::max(1, window / 2)) {
      double ma = 0, mb = 0;
      for (int y = y0; y < y0 + window; ++y)
        for (int x = x0; x < x0 + window; ++x) {
          size_t index = size_t(y) * size_t(a.width) + size_t(x);
          ma += la[index], mb += lb[index];
        }
      double n = double(window) * window;
      ma /= n, mb /= n;
      double va = 0, vb = 0, cov = 0;
      for (int y = y0; y < y0 + window; ++y)
        for (int x = x0; x < x0 + window; ++x) {
          size_t index = size_t(y) * size_t(a.width) + size_t(x);
          double da = la[index] - ma, db = lb[index] - mb;
          va += da * da, vb += db * db, cov += da * db;
        }
      va /= n - 1, vb /= n - 1, cov /= n - 1;
      sum += ((2 * ma * mb + c1) * (2 * cov + c2)) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
      ++count;
    }
  difference.ssim = count ? sum / count : 1;
  return difference;
}

}  // namespace fathom
