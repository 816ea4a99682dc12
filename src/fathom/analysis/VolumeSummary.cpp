#include "fathom/analysis/VolumeSummary.h"

#include "fathom/volume/DisplayRange.h"

#include <cstdio>
#include <vector>

namespace fathom {

nlohmann::json toJson(const Statistics& stats) {
  nlohmann::json quantiles = nlohmann::json::object();
  for (size_t index = 0; index < stats.levels.size(); ++index) {
    char key[16];
    std::snprintf(key, sizeof key, "p%g", stats.levels[index] * 100);
    quantiles[key] = stats.quantiles[index];
  }
  return {{"min", stats.min}, {"max", stats.max}, {"mean", stats.mean}, {"std", stats.std},
          {"quantiles", quantiles}, {"non_finite", stats.nonFiniteCount}};
}

Statistics volumeStatistics(const Volume& volume) {
  if (volume.channelCount() == 1) return computeStatistics(volume.channel(0));
  std::vector<float> all;
  all.reserve(size_t(volume.voxelCount()) * size_t(volume.channelCount()));
  for (int channel = 0; channel < volume.channelCount(); ++channel)
    all.insert(all.end(), volume.channel(channel).begin(), volume.channel(channel).end());
  return computeStatistics(all);
}

nlohmann::json volumeSummary(const Volume& volume, const std::string& file, const Statistics& all) {
  std::vector<DisplayDefaults> display;
  // One channel: the statistics of all channels are its own, computed once.
  for (int channel = 0; channel < volume.channelCount(); ++channel)
    display.push_back(volume.channelCount() == 1 ? displayDefaults(volume.channel(0), all, RangeRule::Auto)
                                                 : displayDefaults(volume.channel(channel), RangeRule::Auto));
  return volumeSummary(volume, file, all, display);
}

nlohmann::json volumeSummary(const Volume& volume, const std::string& file, const Statistics& all,
                             std::span<const DisplayDefaults> display) {
  const Grid& grid = volume.grid();
  nlohmann::json info;
  info["file"] = file;
  info["dims"] = {grid.dims.x, grid.dims.y, grid.dims.z};
  info["type"] = std::string(toString(volume.storedType()));
  info["spacing"] = {grid.spacing.x, grid.spacing.y, grid.spacing.z};
  info["unit"] = grid.unit;
  info["origin"] = {grid.origin.x, grid.origin.y, grid.origin.z};
  info["direction"] = grid.direction;
  info["channels"] = volume.channelCount();
  // Statistics over all channels together, and per channel when there are several.
  // Keep the object alive: a range-for over items() of a temporary reads freed memory.
  nlohmann::json summary = toJson(all);
  for (auto& [key, value] : summary.items()) info[key] = value;
  if (volume.channelCount() > 1) {
    info["channel_stats"] = nlohmann::json::array();
    for (int channel = 0; channel < volume.channelCount(); ++channel)
      info["channel_stats"].push_back(toJson(computeStatistics(volume.channel(channel))));
  }
  // How each channel is shown by default (range_rule auto), so a dark or foggy picture can be
  // explained from `info` alone.
  info["display"] = nlohmann::json::array();
  for (const DisplayDefaults& channel : display) info["display"].push_back(toJson(channel));
  if (auto range = displayRangeOf(volume)) info["file_display_range"] = *range;
  info["memory_bytes"] = volume.memoryBytes();
  info["stored_bytes"] = volume.storedBytes();
  info["metadata"] = volume.metadata;
  return info;
}

}  // namespace fathom
