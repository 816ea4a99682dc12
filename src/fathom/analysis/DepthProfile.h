#pragma once
// How intensity drifts with depth (photobleaching, attenuation in microscopy stacks): per
// z-slice statistics of one channel.
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

struct SliceStatistics {
  int64_t z = 0;
  double mean = 0;
  double p1 = 0, p50 = 0, p99 = 0;  // percentiles of the slice
};

// One entry per z-slice of channel `channel` (ParameterError if it does not exist).
std::vector<SliceStatistics> depthProfile(const Volume& volume, int channel = 0);

}  // namespace fathom
