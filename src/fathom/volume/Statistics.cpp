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
  bool whole = true;
};

Moments merge(Moments a, const Moments& b) {
  a.min = std::min(a.min, b.min);
  a.max = std::max(a.max, b.max);
  a.sum += b.sum;
  a.sumSquares += b.sumSquares;
  a.count += b.count;
  a.nonFinite += b.nonFinite;
  a.whole = a.whole && b.whole;
  return a;
}

constexpr int kFineBins = 1 << 16;

// Each of a few pieces of the values counts into a histogram of its own, then the pieces' counts
// are summed bin by bin, both in parallel: no locks, and no partial per small task (a reduction
// would copy 65536 counts at every split).
std::shared_ptr<FineHistogram> fineHistogram(std::span<const float> values, const Statistics& stats) {
  auto histogram = std::make_shared<FineHistogram>();
  const double range = stats.max - stats.min;
  histogram->low = stats.min;
  histogram->exact = stats.wholeNumbers && range < kFineBins;
  const size_t bins = histogram->exact ? size_t(range) + 1 : size_t(kFineBins);
  histogram->step = histogram->exact ? 1.0 : range > 0 ? range / (kFineBins - 1) : 1.0;
  const double scale = histogram->exact ? 1.0 : range > 0 ? (kFineBins - 1) / range : 0.0;
  const double offset = histogram->exact ? 0.0 : 0.5;
  const Pieces pieces(int64_t(values.size()), int64_t(1) << 18);
  std::vector<std::vector<uint32_t>> counts(static_cast<size_t>(pieces.count()));
  pieces.forEach([&](int64_t piece, int64_t first, int64_t last) {
    std::vector<uint32_t>& local = counts[size_t(piece)];
    local.assign(bins, 0);
    for (int64_t index = first; index < last; ++index) {
      const float value = values[size_t(index)];
      if (!std::isfinite(value)) continue;
      ++local[size_t((double(value) - stats.min) * scale + offset)];
    }
  });
  histogram->counts.assign(bins, 0);
  parallelFor(0, int64_t(bins), 4096, [&](int64_t begin, int64_t end) {
    for (const auto& local : counts)
      for (int64_t bin = begin; bin < end; ++bin) histogram->counts[size_t(bin)] += local[size_t(bin)];
  });
  return histogram;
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
        bool whole = local.whole;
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
          whole = whole && value == std::nearbyint(value);
          ++local.count;
        }
        local.whole = whole;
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
  stats.wholeNumbers = moments.whole;
  double meanCentered = moments.sum / double(moments.count);
  stats.mean = shift + meanCentered;
  stats.std = std::sqrt(std::max(0.0, moments.sumSquares / double(moments.count) - meanCentered * meanCentered));

  // Quantiles from the fine histogram avoid copying and sorting the volume.
  stats.histogram = fineHistogram(values, stats);
  for (double level : stats.levels) stats.quantiles.push_back(quantileOf(stats, level));
  return stats;
}

double quantileOf(const Statistics& stats, double level) {
  if (stats.count == 0 || !stats.histogram) return 0.0;
  const FineHistogram& histogram = *stats.histogram;
  const double target = std::clamp(level, 0.0, 1.0) * double(stats.count - 1);
  int64_t cumulative = 0;
  size_t bin = 0;
  for (; bin < histogram.counts.size(); ++bin) {
    cumulative += histogram.counts[bin];
    if (double(cumulative) > target) break;
  }
  return std::min(stats.max, histogram.valueOf(std::min(bin, histogram.counts.size() - 1)));
}

std::optional<double> medianDeviation(const Statistics& stats, double center, double upTo,
                                      std::optional<double> excluded) {
  // Bins one apart and an integer center: the bins at distance d from the center's are exactly the
  // values at deviation d, so walking outwards visits the deviations in sorted order.
  if (!stats.histogram || !stats.histogram->exact || center != std::nearbyint(center)) return std::nullopt;
  const FineHistogram& histogram = *stats.histogram;
  const int64_t bins = int64_t(histogram.counts.size());
  auto counted = [&](int64_t bin) -> int64_t {
    if (bin < 0 || bin >= bins) return 0;
    const double value = histogram.valueOf(size_t(bin));
    if (value > upTo || (excluded && value == *excluded)) return 0;
    return histogram.counts[size_t(bin)];
  };
  int64_t total = 0;
  for (int64_t bin = 0; bin < bins; ++bin) total += counted(bin);
  if (total == 0) return 0.0;
  // Whole numbers make whole deviations, and a median of whole deviations jumps by a third at a
  // noise of a few counts (3 or 4 for Poisson(20)). As for grouped data, each deviation d >= 1
  // stands for the deviations in [d - 1/2, d + 1/2], and the median is interpolated in the group
  // that holds the middle.
  const double middle = 0.5 * double(total);
  const int64_t centerBin = int64_t(center - histogram.low);
  const int64_t farthest = std::abs(centerBin) + bins;
  int64_t before = 0;
  for (int64_t distance = 0; distance <= farthest; ++distance) {
    const int64_t group = counted(centerBin - distance) + (distance > 0 ? counted(centerBin + distance) : 0);
    // More than half the values at the center itself (a background clipped at one value): the
    // middle deviation is 0, as nth_element finds it; no interpolation makes them noisy.
    if (distance == 0 && double(group) > middle) return 0.0;
    if (distance > 0 && group > 0 && double(before + group) >= middle)
      return double(distance) - 0.5 + (middle - double(before)) / double(group);
    before += group;
  }
  return double(farthest);
}

}  // namespace fathom
