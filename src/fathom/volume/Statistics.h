#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace fathom {

// A fine histogram of a channel's finite values: 65536 bins over min..max, or one bin per value
// when the values are whole numbers spanning fewer than 65536 (every 8- and 16-bit volume), in
// which case what is read from it is exact.
struct FineHistogram {
  double low = 0;   // the value of bin 0
  double step = 1;  // between bins
  bool exact = false;
  std::vector<int64_t> counts;
  double valueOf(size_t bin) const { return low + step * double(bin); }
};

struct Statistics {
  double min = 0, max = 0, mean = 0, std = 0;  // std: population standard deviation
  int64_t count = 0;
  int64_t nonFiniteCount = 0;  // NaN and infinities, excluded from everything else
  bool wholeNumbers = true;    // every finite value is an integer
  // Quantiles at `levels` (e.g. 0.01, 0.5, 0.99): the value of rank floor(level * (count-1)) in
  // sorted order (numpy's method='lower'), read off the fine histogram: exact for whole numbers
  // spanning fewer than 65536, otherwise within (max-min)/65535 of the exact value.
  std::vector<double> levels;
  std::vector<double> quantiles;
  std::shared_ptr<const FineHistogram> histogram;  // shared: statistics are copied around
};

// Two parallel passes over the values (moments, then the fine histogram).
Statistics computeStatistics(std::span<const float> values,
                             std::vector<double> quantileLevels = {0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99});

// The quantile at `level` read off the statistics' fine histogram, as computeStatistics reads its
// levels (any level, not only those asked for then); 0 without counted values.
double quantileOf(const Statistics& stats, double level);

// The median of |v - center| over the counted values v <= upTo, leaving out the values equal to
// `excluded` when given, read off an exact fine histogram (whole numbers) and interpolated within
// the whole deviation that holds it; empty when the histogram is not exact or `center` is not a
// whole number.
std::optional<double> medianDeviation(const Statistics& stats, double center, double upTo,
                                      std::optional<double> excluded = std::nullopt);

}  // namespace fathom
