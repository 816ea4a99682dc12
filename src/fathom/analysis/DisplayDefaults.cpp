#include "fathom/analysis/DisplayDefaults.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "fathom/analysis/Histogram.h"
#include "fathom/analysis/Smoothing.h"
#include "fathom/core/Parallel.h"
#include "fathom/core/Error.h"
#include "fathom/volume/Statistics.h"

namespace fathom {
namespace {

std::string describe(const char* format, double a, double b, double c = 0) {
  char text[160];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

}  // namespace

RangeRule rangeRuleFromName(const std::string& name) {
  if (name == "auto") return RangeRule::Auto;
  if (name == "file") return RangeRule::File;
  if (name == "minmax") return RangeRule::MinMax;
  throw ParameterError("range rule '" + name + "' is not one of auto, file, minmax");
}

namespace {

// The counts of `options`' bins (an explicit range) read off an exact fine histogram: the same
// counts computeHistogram finds, without another pass over the voxels.
Histogram rebinned(const FineHistogram& fine, const HistogramOptions& options) {
  Histogram histogram;
  histogram.low = *options.low;
  histogram.high = *options.high;
  histogram.counts.assign(size_t(options.bins), 0.0);
  const double scale = options.bins / (histogram.high - histogram.low);
  for (size_t bin = 0; bin < fine.counts.size(); ++bin) {
    const double value = fine.valueOf(bin);
    if (value < histogram.low || value > histogram.high) continue;
    histogram.counts[size_t(std::min(options.bins - 1, int((value - histogram.low) * scale)))] += double(fine.counts[bin]);
  }
  return histogram;
}

// The deviation |v - center| of rank n / 2 among the n finite values v <= upTo (other than
// `excluded`): the element nth_element would put in the middle, found in parallel passes without
// copying the values -- the largest deviation, a histogram of the deviations that finds the bin
// holding that rank, then a selection among the few values in that bin.
float middleDeviation(std::span<const float> values, double center, double upTo, std::optional<double> excluded) {
  auto deviationOf = [&](float value, float& deviation) {
    if (!std::isfinite(value) || value > upTo || (excluded && value == float(*excluded))) return false;
    deviation = float(std::fabs(value - center));
    return true;
  };
  struct Extent {
    int64_t count = 0;
    float largest = 0;
  };
  const Extent extent = parallelReduce(
      0, int64_t(values.size()), 1 << 16, Extent{},
      [&](int64_t begin, int64_t end, Extent local) {
        float deviation = 0;
        for (int64_t index = begin; index < end; ++index)
          if (deviationOf(values[size_t(index)], deviation)) ++local.count, local.largest = std::max(local.largest, deviation);
        return local;
      },
      [](Extent a, const Extent& b) { return Extent{a.count + b.count, std::max(a.largest, b.largest)}; });
  if (extent.count == 0 || extent.largest == 0) return 0.0f;
  constexpr int kBins = 1 << 16;
  const double scale = kBins / double(extent.largest);
  auto binOf = [&](float deviation) { return std::min(kBins - 1, int(double(deviation) * scale)); };
  const Pieces pieces(int64_t(values.size()), int64_t(1) << 18);
  std::vector<std::vector<uint32_t>> counts(static_cast<size_t>(pieces.count()));
  pieces.forEach([&](int64_t piece, int64_t first, int64_t last) {
    counts[size_t(piece)].assign(kBins, 0);
    float deviation = 0;
    for (int64_t index = first; index < last; ++index)
      if (deviationOf(values[size_t(index)], deviation)) ++counts[size_t(piece)][size_t(binOf(deviation))];
  });
  const int64_t rank = extent.count / 2;
  int64_t before = 0;
  int middleBin = 0;
  for (; middleBin < kBins; ++middleBin) {
    int64_t inBin = 0;
    for (const auto& local : counts) inBin += local[size_t(middleBin)];
    if (before + inBin > rank) break;
    before += inBin;
  }
  std::vector<std::vector<float>> candidates(static_cast<size_t>(pieces.count()));
  pieces.forEach([&](int64_t piece, int64_t first, int64_t last) {
    float deviation = 0;
    for (int64_t index = first; index < last; ++index)
      if (deviationOf(values[size_t(index)], deviation) && binOf(deviation) == middleBin)
        candidates[size_t(piece)].push_back(deviation);
  });
  std::vector<float> inMiddle;
  for (const auto& local : candidates) inMiddle.insert(inMiddle.end(), local.begin(), local.end());
  auto middle = inMiddle.begin() + (rank - before);
  std::nth_element(inMiddle.begin(), middle, inMiddle.end());
  return *middle;
}

// One pass of statistics serves the background and the range: the quantiles both read.
BackgroundEstimate backgroundOf(std::span<const float> values, const Statistics& stats) {
  BackgroundEstimate estimate;
  if (stats.count == 0) return estimate;
  double low = quantileOf(stats, 0.001), median = quantileOf(stats, 0.5);
  if (!(median > low)) {
    // More than half the voxels share one value (a clipped or padded background): that is it.
    estimate.level = median;
  } else {
    // The mode of the darker half: the background of a sparse sample, and of a dense one the
    // darkest tissue rather than the objects. Whole-number data gets whole-number bins, so no
    // comb of empty bins makes a false mode.
    HistogramOptions options{.bins = 512, .low = low, .high = median};
    if (stats.wholeNumbers) {
      options.low = std::floor(low) - 0.5;
      options.high = std::ceil(median) + 0.5;
      options.bins = int(std::clamp(options.high.value() - options.low.value(), 1.0, 512.0));
    }
    Histogram histogram = stats.wholeNumbers && stats.histogram && stats.histogram->exact
                              ? rebinned(*stats.histogram, options)
                              : computeHistogram(values, options);
    std::vector<double> counts = smoothGaussian(histogram.counts, 1.5);
    int mode = int(std::max_element(counts.begin(), counts.end()) - counts.begin());
    estimate.level = histogram.binCenter(mode);
  }
  // The background's spread: the deviations of the darker half from the level (1.4826 times their
  // median is the standard deviation of a normal). Not the neighbour differences of
  // estimateNoise: a flat (clipped, windowed) background has none, and those of the objects'
  // edges would be taken for its noise.
  // Whole-number data (every 8- and 16-bit volume) reads the median deviation off the statistics'
  // exact histogram; other data sorts its deviations.
  auto spread = [&](double upTo, std::optional<double> excluded) {
    if (auto deviation = medianDeviation(stats, estimate.level, upTo, excluded)) return 1.4826 * *deviation;
    return 1.4826 * double(middleDeviation(values, estimate.level, upTo, excluded));
  };
  estimate.noise = spread(median, std::nullopt);
  if (estimate.noise == 0) {
    // A background clipped at one value (a confocal's zeros) hides its noise below the clip: the
    // darker three quarters that are not at the level show it.
    estimate.noise = spread(quantileOf(stats, 0.75), estimate.level);
  }
  return estimate;
}

}  // namespace

nlohmann::json toJson(const DisplayDefaults& defaults) {
  return {{"background", defaults.background.level},
          {"noise", defaults.background.noise},
          {"range", defaults.range},
          {"opacity_start", defaults.opacityStart},
          {"rule", defaults.rule}};
}

BackgroundEstimate estimateBackground(std::span<const float> values) {
  return backgroundOf(values, computeStatistics(values, {}));
}

DisplayDefaults displayDefaults(std::span<const float> values, RangeRule rule,
                                std::optional<std::array<double, 2>> fileRange) {
  return displayDefaults(values, computeStatistics(values, {}), rule, fileRange);
}

DisplayDefaults displayDefaults(std::span<const float> values, const Statistics& stats, RangeRule rule,
                                std::optional<std::array<double, 2>> fileRange) {
  DisplayDefaults defaults;
  double minimum = stats.count ? stats.min : 0, maximum = stats.count ? stats.max : 1;
  if (!(maximum > minimum)) maximum = minimum + 1;
  defaults.background = backgroundOf(values, stats);
  const BackgroundEstimate& background = defaults.background;
  // Above the background by 2.5 noise deviations, a voxel is an object's with 99.4% confidence
  // (Gaussian noise). Three deviations (99.9%) lost the faint rims of objects: on synthetic stacks
  // with known objects the picture's overlap with them fell from 0.73-0.80 to 0.69-0.75, while the
  // shared stacks showed no more background at 2.5.
  double threshold = std::clamp(background.level + 2.5 * background.noise, minimum, maximum);

  defaults.projectionTop = maximum;
  if (rule == RangeRule::MinMax) {
    defaults.range = {minimum, maximum};
    defaults.opacityStart = minimum;
    defaults.rule = describe("minimum %g .. maximum %g", minimum, maximum);
    return defaults;
  }
  if (rule == RangeRule::File && fileRange) {
    defaults.range = *fileRange;
    defaults.projectionTop = (*fileRange)[1];
    defaults.opacityStart = std::clamp(threshold, (*fileRange)[0], (*fileRange)[1]);
    defaults.rule = describe("the file's display range %g .. %g", (*fileRange)[0], (*fileRange)[1]);
    return defaults;
  }
  double high = stats.count ? quantileOf(stats, 0.999) : maximum;
  defaults.projectionTop = std::max(high, stats.count ? quantileOf(stats, 0.9999) : maximum);
  // Objects rarer than one voxel in a thousand put the 99.9th percentile in the noise: the top
  // then goes at least well above it.
  high = std::min(maximum, std::max(high, background.level + 8 * background.noise));
  double low = std::clamp(background.level, minimum, maximum);
  if (!(high > low)) {
    defaults.projectionTop = maximum;
    defaults.range = {minimum, maximum};
    defaults.opacityStart = minimum;
    defaults.rule = describe("minimum %g .. maximum %g (no background found)", minimum, maximum);
    return defaults;
  }
  // The colormap starts where the opacity does: what is drawn at all is drawn visibly, not in the
  // near-black of the background's own level.
  defaults.opacityStart = std::min(threshold, low + 0.5 * (high - low));
  defaults.range = {defaults.opacityStart, high};
  defaults.rule = describe("background %g + 2.5 noise = %g .. 99.9th percentile %g", low, defaults.opacityStart, high);
  return defaults;
}

}  // namespace fathom
