#pragma once
// What a volume holds, as one JSON object: geometry, voxel type, value statistics (all channels
// together and per channel), memory, the file's metadata. `fathom info --json` prints it and the
// explorer serves it (/api/volume), so the two never describe a volume differently.
#include <nlohmann/json.hpp>

#include <span>
#include <string>

#include "fathom/analysis/DisplayDefaults.h"
#include "fathom/volume/Statistics.h"
#include "fathom/volume/Volume.h"

namespace fathom {

nlohmann::json toJson(const Statistics& statistics);

// The statistics of all channels' values together.
Statistics volumeStatistics(const Volume& volume);

// `file` is the name shown for the volume (the path it was read from); `all` is
// volumeStatistics(volume), for callers that print it too; `display` each channel's default look
// under range_rule auto (displayDefaults), for callers that keep them.
nlohmann::json volumeSummary(const Volume& volume, const std::string& file, const Statistics& all,
                             std::span<const DisplayDefaults> display);
// The same, computing the statistics and defaults.
nlohmann::json volumeSummary(const Volume& volume, const std::string& file, const Statistics& all);
inline nlohmann::json volumeSummary(const Volume& volume, const std::string& file) {
  return volumeSummary(volume, file, volumeStatistics(volume));
}

}  // namespace fathom
