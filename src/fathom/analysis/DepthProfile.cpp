#include "fathom/analysis/DepthProfile.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"
#include "fathom/volume/Statistics.h"

namespace fathom {

std::vector<SliceStatistics> depthProfile(const Volume& volume, int channel) {
  if (channel < 0 || channel >= volume.channelCount())
    throw ParameterError("depth profile: channel " + std::to_string(channel) + " does not exist (the volume has " +
                         std::to_string(volume.channelCount()) + ")");
  const Index3 dims = volume.dims();
  const int64_t sliceSize = dims.x * dims.y;
  std::span<const float> values = volume.channel(channel);
  std::vector<SliceStatistics> profile(size_t(dims.z));
  parallelFor(0, dims.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z) {
      Statistics stats = computeStatistics(values.subspan(size_t(z * sliceSize), size_t(sliceSize)), {0.01, 0.5, 0.99});
      profile[size_t(z)] = {z, stats.mean, stats.quantiles[0], stats.quantiles[1], stats.quantiles[2]};
    }
  });
  return profile;
}

}  // namespace fathom
