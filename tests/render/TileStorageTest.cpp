// BrickMap's sampling tiles: every one of a tile's 9^3 stored slots holds the voxel at the tile's
// first voxel + slot, clamped to the volume (clamp to edge), once the tile is prepared, also where
// the volume's size is not a multiple of 8, where the next tile lies in another brick and when
// bricks are computed lazily in any order. Its range is the min/max of those voxels, and its
// gradients are the clamped central differences of the same voxels. The expectations are
// computed from the field's values directly, not through the map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "RenderTestSupport.h"
#include "fathom/render/BrickMap.h"

namespace fathom::test {
namespace {

float wave(int64_t x, int64_t y, int64_t z) {
  return float(std::sin(0.37 * double(x * 3 + y * 7 + z * 11)) * 100 + double(x) - 0.5 * double(z));
}

void expectTilesHoldClampedVoxels(BrickMap& map, const Grid& grid, bool shuffled) {
  Index3 tiles = map.tileCounts();
  std::vector<Index3> order;
  for (int64_t tz = 0; tz < tiles.z; ++tz)
    for (int64_t ty = 0; ty < tiles.y; ++ty)
      for (int64_t tx = 0; tx < tiles.x; ++tx) order.push_back({tx, ty, tz});
  if (shuffled) std::shuffle(order.begin(), order.end(), std::mt19937(3));
  auto clamped = [&](int64_t v, int axis) { return std::clamp<int64_t>(v, 0, grid.dims[axis] - 1); };
  auto voxel = [&](int64_t x, int64_t y, int64_t z) { return wave(clamped(x, 0), clamped(y, 1), clamped(z, 2)); };
  const double inverseTwoSpacing[3] = {0.5 / grid.spacing.x, 0.5 / grid.spacing.y, 0.5 / grid.spacing.z};
  constexpr int64_t n = BrickMap::kStored;
  for (const Index3& t : order) {
    float low, high;
    map.prepareTile(t.x, t.y, t.z, low, high);
    ASSERT_TRUE(map.makeGradientTile(t.x, t.y, t.z, true));
    const int64_t index = map.tileIndex(t.x, t.y, t.z);
    const float* values = map.tileValues(index);
    const float* gradients = map.tileGradients(index);
    float expectedLow = std::numeric_limits<float>::infinity(), expectedHigh = -expectedLow;
    for (int64_t lz = 0; lz < n; ++lz)
      for (int64_t ly = 0; ly < n; ++ly)
        for (int64_t lx = 0; lx < n; ++lx) {
          int64_t x = clamped(8 * t.x + lx, 0), y = clamped(8 * t.y + ly, 1), z = clamped(8 * t.z + lz, 2);
          int64_t slot = (lz * n + ly) * n + lx;
          ASSERT_EQ(values[slot], wave(x, y, z)) << "tile " << t.x << "," << t.y << "," << t.z << " slot " << lx << "," << ly << "," << lz;
          expectedLow = std::min(expectedLow, wave(x, y, z));
          expectedHigh = std::max(expectedHigh, wave(x, y, z));
          const float expectedGradient[3] = {
              float((double(voxel(x + 1, y, z)) - voxel(x - 1, y, z)) * inverseTwoSpacing[0]),
              float((double(voxel(x, y + 1, z)) - voxel(x, y - 1, z)) * inverseTwoSpacing[1]),
              float((double(voxel(x, y, z + 1)) - voxel(x, y, z - 1)) * inverseTwoSpacing[2])};
          for (int axis = 0; axis < 3; ++axis)
            ASSERT_NEAR(gradients[3 * slot + axis], expectedGradient[axis], 1e-3f) << "axis " << axis;
        }
    EXPECT_EQ(low, expectedLow);
    EXPECT_EQ(high, expectedHigh);
  }
}

TEST(TileStorage, SlotsHoldTheClampedVoxelsOfADenseField) {
  Grid grid;
  grid.dims = {45, 20, 17};  // not multiples of 8; bricks of 16 put tiles' last slots in other bricks
  grid.spacing = {1.0, 0.5, 2.0};
  auto values = std::make_shared<std::vector<float>>(size_t(grid.voxelCount()));
  for (int64_t z = 0; z < grid.dims.z; ++z)
    for (int64_t y = 0; y < grid.dims.y; ++y)
      for (int64_t x = 0; x < grid.dims.x; ++x) (*values)[size_t(grid.index(x, y, z))] = wave(x, y, z);
  DenseField field(grid, values, 16);
  BrickMap map(field);
  expectTilesHoldClampedVoxels(map, grid, false);
}

TEST(TileStorage, SlotsHoldTheClampedVoxelsWhenBricksAreComputedLazilyInAnyOrder) {
  Grid grid;
  grid.dims = {33, 24, 9};
  LazyField field(grid, [](int64_t x, int64_t y, int64_t z) { return wave(x, y, z); }, 8);
  BrickMap map(field);
  expectTilesHoldClampedVoxels(map, grid, true);
}

TEST(TileStorage, ASingleVoxelVolumeRepeatsItsVoxel) {
  Grid grid;
  grid.dims = {1, 1, 1};
  DenseField field(grid, std::make_shared<std::vector<float>>(1, 7.f), 8);
  BrickMap map(field);
  float low, high;
  map.prepareTile(0, 0, 0, low, high);
  EXPECT_EQ(low, 7.f);
  EXPECT_EQ(high, 7.f);
  for (int64_t slot = 0; slot < BrickMap::kTileValues; ++slot) ASSERT_EQ(map.tileValues(0)[slot], 7.f);
}

}  // namespace
}  // namespace fathom::test
