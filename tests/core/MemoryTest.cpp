#include <gtest/gtest.h>

#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/volume/Statistics.h"
#include "fathom/volume/Volume.h"

namespace fathom {

TEST(Memory, CheckedProductDetectsOverflow) {
  EXPECT_EQ(checkedProduct({2, 3, 7}, "x"), 42u);
  EXPECT_THROW(checkedProduct({uint64_t(1) << 40, uint64_t(1) << 30}, "huge"), InputError);
}

TEST(Memory, VolumeRefusesMoreThanAvailableBeforeAllocating) {
  Grid grid;
  grid.dims = {100000, 100000, 100000};
  EXPECT_THROW(Volume(grid, 1, VoxelType::U8), OutOfMemoryError);
  grid.dims = {int64_t(1) << 40, int64_t(1) << 40, 1 << 20};
  EXPECT_THROW(Volume(grid, 1, VoxelType::U8), InputError);
}

TEST(Memory, FormatBytes) {
  EXPECT_EQ(formatBytes(512), "512 B");
  EXPECT_EQ(formatBytes(1536), "1.5 KiB");
}

TEST(Statistics, HandComputedMomentsAndQuantiles) {
  // Values 1..5: mean 3, population variance 2, median 3.
  std::vector<float> values{5, 1, 4, 2, 3};
  Statistics stats = computeStatistics(values, {0.0, 0.5, 1.0});
  EXPECT_DOUBLE_EQ(stats.min, 1);
  EXPECT_DOUBLE_EQ(stats.max, 5);
  EXPECT_NEAR(stats.mean, 3, 1e-12);
  EXPECT_NEAR(stats.std, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(stats.quantiles[0], 1, 1e-3);
  EXPECT_NEAR(stats.quantiles[1], 3, 1e-3);
  EXPECT_NEAR(stats.quantiles[2], 5, 1e-3);
}

TEST(Statistics, IgnoresNonFiniteValues) {
  std::vector<float> values{1, std::numeric_limits<float>::quiet_NaN(), 3};
  Statistics stats = computeStatistics(values, {});
  EXPECT_EQ(stats.nonFiniteCount, 1);
  EXPECT_DOUBLE_EQ(stats.mean, 2);
}

}  // namespace fathom
