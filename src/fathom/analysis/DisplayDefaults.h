#pragma once
// What a channel looks like before anyone tunes it: where the colormap's ends go and where the
// default opacity starts to rise. Fluorescence stacks are mostly a dark, noisy background with
// sparse bright objects; spanning the colormap over min..max makes them black (95% of a confocal
// stack sits in the bottom 2% of its range), and a ramp from the minimum makes the background
// fog. So by default the range runs from the background level to a high quantile, and the
// opacity stays zero up to the background plus three times its noise (docs/rendering.md,
// "Defaults").
#include <nlohmann/json_fwd.hpp>

#include <array>
#include <optional>
#include <span>
#include <string>


#include "fathom/volume/Statistics.h"

namespace fathom {

struct BackgroundEstimate {
  double level = 0;  // the most frequent intensity among the darker half of the voxels
  double noise = 0;  // the background's standard deviation (robust: from the darker half's deviations)
};

// Of a whole channel. Non-finite values are ignored.
BackgroundEstimate estimateBackground(std::span<const float> values);

enum class RangeRule {
  Auto,    // background level .. 99.9th percentile
  File,    // the file's display range where it has one, else Auto
  MinMax,  // the channel's minimum .. maximum
};
RangeRule rangeRuleFromName(const std::string& name);  // ParameterError for others

struct DisplayDefaults {
  std::array<double, 2> range{0, 1};  // intensities at the colormap's ends
  double opacityStart = 0;            // the default ramp is 0 up to here
  // The colormap's top in the projections (mip, average): the 99.99th percentile, since a
  // projection shows the upper tail of the values (a CT's MIP is bone almost everywhere).
  double projectionTop = 1;
  BackgroundEstimate background;
  std::string rule;                   // how the range was chosen, for messages and the explorer
};

// `fileRange`: the display range the file was saved with (displayRangeOf), if any.
DisplayDefaults displayDefaults(std::span<const float> values, RangeRule rule,
                                std::optional<std::array<double, 2>> fileRange = std::nullopt);
// The same from statistics already computed over `values` (computeStatistics, any levels).
DisplayDefaults displayDefaults(std::span<const float> values, const Statistics& stats, RangeRule rule,
                                std::optional<std::array<double, 2>> fileRange = std::nullopt);

// {"background", "noise", "range", "opacity_start", "rule"}: what `info --json` and the explorer say.
nlohmann::json toJson(const DisplayDefaults& defaults);

}  // namespace fathom
