#include "fathom/analysis/Smoothing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fathom/core/Error.h"

namespace fathom {

std::vector<double> smoothGaussian(std::span<const double> signal, double sigmaBins) {
  if (!std::isfinite(sigmaBins) || sigmaBins < 0)
    throw ParameterError("histogram smoothing: sigma must be a finite number >= 0 bins (got " +
                         std::to_string(sigmaBins) + ")");
  // Wider than the histogram itself smooths nothing away that a narrower kernel would keep, and
  // its kernel (8 sigma long) would be allocated and walked for every bin.
  if (sigmaBins > double(std::max<size_t>(signal.size(), 1)))
    throw ParameterError("histogram smoothing: sigma " + std::to_string(int64_t(sigmaBins)) + " bins is wider than the " +
                         std::to_string(signal.size()) + "-bin histogram");
  std::vector<double> result(signal.begin(), signal.end());
  if (sigmaBins == 0 || signal.empty()) return result;
  const int radius = int(std::ceil(4 * sigmaBins));
  std::vector<double> kernel(size_t(2 * radius + 1));
  for (int offset = -radius; offset <= radius; ++offset)
    kernel[size_t(offset + radius)] = std::exp(-0.5 * offset * offset / (sigmaBins * sigmaBins));
  const int size = int(signal.size());
  for (int index = 0; index < size; ++index) {
    double sum = 0, weight = 0;
    for (int offset = std::max(-radius, -index); offset <= std::min(radius, size - 1 - index); ++offset) {
      double w = kernel[size_t(offset + radius)];
      sum += w * signal[size_t(index + offset)];
      weight += w;
    }
    result[size_t(index)] = sum / weight;
  }
  return result;
}

Histogram smoothed(const Histogram& histogram, double sigmaBins) {
  Histogram result = histogram;
  result.counts = smoothGaussian(histogram.counts, sigmaBins);
  return result;
}

}  // namespace fathom
