#include "fathom/volume/Statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fathom/core/Parallel.h"

namespace fathom {
namespace {
struct Moments {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  double sum = 0, sumSquares = 0;  // of (value - shift), for numerical stability
  int64_t count = 0, nonFinite = 0;
};

Moments merge(Moments a, const Moments& b) {
  a.min = std::min(a.min, b.min);
  a.max = std::max(a.max, b.max);
  a.sum += b.sum;
  a.sumSquares += b.sumSquares;
  a.count += b.count;
  a.nonFinite += b.nonFinite;
  return a;
}
}  // namespace

Statistics computeStatistics(std::span<const float> values, std::vector<double> quantileLevels) {
  Statistics stats;
  stats.levels = std::move(quantileLevels);
  if (values.empty()) return stats;
  size_t firstFinite = 0;
  while (firstFinite < values.size() && !std::isfinite(values[firstFinite])) ++firstFinite;
  const double shift = firstFinite < values.size() ? values[firstFinite] : 0.0;

  Moments moments = parallelReduce(
      0, int64_t(values.size()), 1 << 16, Moments{},
      [&](int64_t begin, int64_t end, Moments local) {
        for (int64_t index = begin; index < end; ++index) {
          float value = values[size_t(index)];
          if (!std::isfinite(value)) {
            ++local.nonFinite;
            continue;
          }
          double centered = double(value) - shift;
          local.min = std::min(local.min, double(value));
          local.max = std::max(local.max, double(value));
          local.sum += centered;
          local.sumSquares += centered * centered;
          ++local.count;
        }
        return local;
      },
      merge);

  stats.count = moments.count;
  stats.nonFiniteCount = moments.nonFinite;
  if (moments.count == 0) {
    stats.quantiles.assign(stats.levels.size(), 0.0);
    return stats;
  }
  stats.min = moments.min;
  stats.max = moments.max;
  double meanCentered = moments.sum / double(moments.count);
  stats.mean = shift + meanCentered;
  stats.std = std::sqrt(std::max(0.0, moments.sumSquares / double(moments.count) - meanCentered * meanCentered));

  // Quantiles from a fine histogram (exact up to one bin) avoid copying and sorting the volume.
  constexpr int binCount = 1 << 16;
  std::vector<int64_t> histogram(binCount, 0);
  double range = stats.max - stats.min;
  for (float value : values) {
    if (!std::isfinite(value)) continue;
    int bin = range > 0 ? int((double(value) - stats.min) / range * (binCount - 1) + 0.5) : 0;
    ++histogram[size_t(bin)];
  }
  for (double level : stats.levels) {
    double target = std::clamp(level, 0.0, 1.0) * double(moments.count - 1);
    int64_t cumulative = 0;
    int bin = 0;
    for (; bin < binCount; ++bin) {
      cumulative += histogram[size_t(bin)];
      if (double(cumulative) > target) break;
    }
    stats.quantiles.push_back(range > 0 ? stats.min + range * double(std::min(bin, binCount - 1)) / (binCount - 1)
                                        : stats.min);
  }
  return stats;
}

}  // namespace fathom
