#include "fathom/scene/ChannelDisplays.h"

#include "fathom/volume/DisplayRange.h"

namespace fathom {

DisplayDefaults ChannelDisplays::get(int channel, RangeRule rule) {
  std::lock_guard lock(mutex_);
  auto key = std::pair{channel, rule};
  if (auto found = defaults_.find(key); found != defaults_.end()) return found->second;
  DisplayDefaults defaults = displayDefaults(volume_->channel(channel), volume_->dims(), rule, displayRangeOf(*volume_));
  defaults_.emplace(key, defaults);
  return defaults;
}

ColoringSettings ChannelDisplays::resolve(ColoringSettings coloring, int channel) {
  if (coloring.range && (!coloring.opacityPoints.empty() || !coloring.layers.empty())) return coloring;
  DisplayDefaults defaults = get(channel, rangeRuleFromName(coloring.rangeRule));
  bool ownRange = coloring.range.has_value();
  if (!ownRange) coloring.range = defaults.range;
  // A range of one's own keeps the documented ramp over it; the default range brings the ramp
  // that leaves the background out.
  if (!ownRange && coloring.opacityPoints.empty() && coloring.layers.empty() && defaults.opacityStart > defaults.range[0])
    coloring.opacityPoints = {{defaults.opacityStart, 0.0}, {defaults.range[1], 1.0}};
  return coloring;
}

}  // namespace fathom
