#include "fathom/analysis/Histogram.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace fathom {

int Histogram::binOf(double value) const {
  if (counts.empty()) return 0;
  double position = (value - low) / binWidth();
  if (!(position >= 0)) return 0;  // also catches NaN
  return std::min(binCount() - 1, int(position));
}

double Histogram::total() const { return std::accumulate(counts.begin(), counts.end(), 0.0); }

namespace {

constexpr int64_t kGrain = 1 << 16;

bool selected(std::span<const uint8_t> mask, size_t index) { return mask.empty() || mask[index] != 0; }

// Minimum and maximum of the finite, selected values; false if there are none.
bool finiteRange(std::span<const float> values, std::span<const uint8_t> mask, double& minimum, double& maximum) {
  float lowest = std::numeric_limits<float>::infinity(), highest = -std::numeric_limits<float>::infinity();
  std::mutex merge;
  parallelFor(0, int64_t(values.size()), kGrain, [&](int64_t begin, int64_t end) {
    float localLow = std::numeric_limits<float>::infinity(), localHigh = -localLow;
    for (int64_t index = begin; index < end; ++index) {
      float value = values[size_t(index)];
      if (!std::isfinite(value) || !selected(mask, size_t(index))) continue;
      localLow = std::min(localLow, value);
      localHigh = std::max(localHigh, value);
    }
    std::lock_guard lock(merge);
    lowest = std::min(lowest, localLow);
    highest = std::max(highest, localHigh);
  });
  if (!(lowest <= highest)) return false;
  minimum = lowest;
  maximum = highest;
  return true;
}

}  // namespace

bool holdsWholeNumbers(std::span<const float> values) {
  return parallelReduce(
      0, int64_t(values.size()), 1 << 16, true,
      [&](int64_t begin, int64_t end, bool whole) {
        for (int64_t index = begin; index < end; ++index) {
          const float value = values[size_t(index)];
          whole = whole && (!std::isfinite(value) || value == std::nearbyint(value));
        }
        return whole;
      },
      [](bool a, bool b) { return a && b; });
}

Histogram computeHistogram(std::span<const float> values, const HistogramOptions& options,
                           std::span<const uint8_t> mask) {
  if (options.bins < 1) throw ParameterError("histogram: bins must be at least 1 (got " + std::to_string(options.bins) + ")");
  if (!mask.empty() && mask.size() != values.size())
    throw ParameterError("histogram: the mask has " + std::to_string(mask.size()) + " entries for " +
                         std::to_string(values.size()) + " values");
  Histogram histogram;
  histogram.counts.assign(size_t(options.bins), 0.0);
  double dataLow = 0, dataHigh = 1;
  // A range given whole needs no pass to find the data's (the counting finds no values if none).
  const bool wholeRangeGiven = options.low && options.high;
  bool any = wholeRangeGiven || finiteRange(values, mask, dataLow, dataHigh);
  bool explicitRange = options.low || options.high;
  histogram.low = options.low.value_or(any ? dataLow : 0.0);
  histogram.high = options.high.value_or(any ? dataHigh : 1.0);
  if (!explicitRange && options.integerValues && any) {
    double steps = dataHigh - dataLow + 1;  // distinct whole values in the range
    double width = std::max(1.0, std::ceil(steps / options.bins));
    histogram.low = dataLow - 0.5;
    histogram.high = histogram.low + width * options.bins;
    // Fewer values than bins: keep one bin per value instead of a mostly empty tail.
    if (steps < options.bins) {
      histogram.counts.assign(size_t(steps), 0.0);
      histogram.high = dataHigh + 0.5;
    }
  }
  if (!explicitRange && histogram.high <= histogram.low) {  // a constant volume
    histogram.low -= 0.5;
    histogram.high += 0.5;
  }
  if (!(histogram.high > histogram.low))
    throw ParameterError("histogram: the range [" + std::to_string(histogram.low) + ", " +
                         std::to_string(histogram.high) + "] is empty");
  if (!any) return histogram;

  const int bins = histogram.binCount();
  const double low = histogram.low, high = histogram.high, scale = bins / (high - low);
  std::mutex merge;
  parallelFor(0, int64_t(values.size()), kGrain, [&](int64_t begin, int64_t end) {
    std::vector<int64_t> local(size_t(bins), 0);
    int64_t outside = 0;
    for (int64_t index = begin; index < end; ++index) {
      float value = values[size_t(index)];
      if (!std::isfinite(value) || !selected(mask, size_t(index))) continue;
      if (value < low || value > high) {
        ++outside;
        continue;
      }
      local[size_t(std::min(bins - 1, int((value - low) * scale)))]++;
    }
    std::lock_guard lock(merge);
    for (int bin = 0; bin < bins; ++bin) histogram.counts[size_t(bin)] += double(local[size_t(bin)]);
    histogram.outside += outside;
  });
  return histogram;
}

Histogram logScaled(const Histogram& histogram) {
  Histogram scaled = histogram;
  for (double& count : scaled.counts) count = std::log10(1.0 + count);
  return scaled;
}

}  // namespace fathom
