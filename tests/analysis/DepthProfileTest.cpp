#include "fathom/analysis/DepthProfile.h"

#include <gtest/gtest.h>

#include "SyntheticVolumes.h"
#include "fathom/analysis/BoundaryIsovalues.h"
#include "fathom/core/Error.h"

namespace fathom {
namespace {

TEST(DepthProfile, PerSliceStatisticsFollowADecay) {
  // Intensity 100·0.9^z: each slice constant, so mean and percentiles equal that value.
  Volume volume = test::makeVolume({8, 6, 5}, [](int64_t, int64_t, int64_t z) { return 100 * std::pow(0.9, double(z)); });
  std::vector<SliceStatistics> profile = depthProfile(volume);
  ASSERT_EQ(profile.size(), 5u);
  for (int z = 0; z < 5; ++z) {
    EXPECT_EQ(profile[size_t(z)].z, z);
    EXPECT_NEAR(profile[size_t(z)].mean, 100 * std::pow(0.9, z), 1e-4);
    EXPECT_NEAR(profile[size_t(z)].p50, 100 * std::pow(0.9, z), 1e-3);
  }
  EXPECT_THROW(depthProfile(volume, 1), ParameterError);
}

TEST(DepthProfile, PerSlabIsovaluesFollowABleachedBoundary) {
  // A ball whose brightness fades with depth (photobleaching): the boundary iso-value in the top
  // slab is about twice that of the bottom one, and each slab's is found.
  Volume volume = test::makeBalls({48, 48, 48}, 0, {{24.2, 23.8, 24.1, 18.5, 200}}, 1.0, 2);
  for (int64_t z = 0; z < 48; ++z)
    for (int64_t y = 0; y < 48; ++y)
      for (int64_t x = 0; x < 48; ++x) volume.at(x, y, z) = float(volume.at(x, y, z) * (1.0 - z / 96.0));
  BoundaryField field = detectBoundaries(volume, 0, 1.0);
  Histogram range = histogramRange(volume.channel(0), 256);
  auto slab = [&](int64_t z0, int64_t z1) {
    IsovalueOptions options;
    options.region = Box{{0, 0, z0}, {48, 48, z1}};
    return isovaluesFromField(field, volume.channel(0), range, options);
  };
  ScaleIsovalues top = slab(6, 14), bottom = slab(34, 42);
  ASSERT_FALSE(top.peaks.empty());
  ASSERT_FALSE(bottom.peaks.empty());
  // Expected midpoints: 100·(1 - z/96) at the slabs' centers (z 10 and 38): 89.6 and 60.4.
  EXPECT_NEAR(top.peaks[0].value, 89.6, 10);
  EXPECT_NEAR(bottom.peaks[0].value, 60.4, 10);
}

}  // namespace
}  // namespace fathom
