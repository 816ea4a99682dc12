// BrickMap's macro cells (2^L bricks per axis) know their value range exactly once every brick in
// them is computed, not before, also where the brick counts are odd and cells are cut by the
// volume's edge. The expected ranges are the plain min/max over each cell's voxel box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "RenderTestSupport.h"
#include "fathom/render/BrickMap.h"

namespace fathom::test {
namespace {

TEST(MacroCells, RangesAreTheMinMaxOfTheirVoxelsOnceAllBricksAreReady) {
  Grid grid;
  grid.dims = {45, 20, 29};  // 8 x 8 bricks: 6 x 3 x 4, cells 3 x 2 x 2, 2 x 1 x 1, 1 x 1 x 1
  auto values = std::make_shared<std::vector<float>>(size_t(grid.voxelCount()));
  for (int64_t z = 0; z < grid.dims.z; ++z)
    for (int64_t y = 0; y < grid.dims.y; ++y)
      for (int64_t x = 0; x < grid.dims.x; ++x)
        (*values)[size_t(grid.index(x, y, z))] = float(std::sin(0.37 * double(x * 3 + y * 7 + z * 11)) * 100 + double(x));
  DenseField field(grid, values, 8);
  BrickMap map(field);
  ASSERT_EQ(map.macroLevels(), 3);
  EXPECT_EQ(map.macroCounts(1), (Index3{3, 2, 2}));
  EXPECT_EQ(map.macroCounts(3), (Index3{1, 1, 1}));
  float low, high;
  // Seven of the eight bricks of cell (0, 0, 0) at level 1: its range is not known yet.
  for (int64_t bz = 0; bz < 2; ++bz)
    for (int64_t by = 0; by < 2; ++by)
      for (int64_t bx = 0; bx < 2; ++bx)
        if (bx + by + bz < 3) map.ensure(bx, by, bz);
  EXPECT_FALSE(map.macroRange(1, 0, 0, 0, low, high));
  map.ensure(1, 1, 1);
  EXPECT_TRUE(map.macroRange(1, 0, 0, 0, low, high));
  EXPECT_FALSE(map.macroRange(3, 0, 0, 0, low, high));
  ASSERT_TRUE(map.learnComputed());
  for (int level = 1; level <= map.macroLevels(); ++level) {
    Index3 counts = map.macroCounts(level);
    int64_t size = int64_t(8) << level;
    for (int64_t cz = 0; cz < counts.z; ++cz)
      for (int64_t cy = 0; cy < counts.y; ++cy)
        for (int64_t cx = 0; cx < counts.x; ++cx) {
          float expectedLow = std::numeric_limits<float>::infinity(), expectedHigh = -expectedLow;
          for (int64_t z = cz * size; z < std::min((cz + 1) * size, grid.dims.z); ++z)
            for (int64_t y = cy * size; y < std::min((cy + 1) * size, grid.dims.y); ++y)
              for (int64_t x = cx * size; x < std::min((cx + 1) * size, grid.dims.x); ++x) {
                expectedLow = std::min(expectedLow, (*values)[size_t(grid.index(x, y, z))]);
                expectedHigh = std::max(expectedHigh, (*values)[size_t(grid.index(x, y, z))]);
              }
          ASSERT_TRUE(map.macroRange(level, cx, cy, cz, low, high)) << "level " << level;
          EXPECT_EQ(low, expectedLow) << "level " << level << " cell " << cx << ", " << cy << ", " << cz;
          EXPECT_EQ(high, expectedHigh) << "level " << level << " cell " << cx << ", " << cy << ", " << cz;
        }
  }
}

}  // namespace
}  // namespace fathom::test
