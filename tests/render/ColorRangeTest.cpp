// The intensity range a channel's colormap spans when the coloring gives none.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "RenderTestSupport.h"
#include "fathom/render/VolumeRenderer.h"

namespace fathom {
namespace {

std::shared_ptr<DenseField> fieldOf(Index3 dims, std::vector<float> values) {
  Grid grid;
  grid.dims = dims;
  return std::make_shared<DenseField>(grid, std::make_shared<std::vector<float>>(std::move(values)));
}

TEST(ColorRange, IsTheRangeOfTheFiniteValues) {
  const Index3 dims{40, 40, 50};  // 80000 values: several chunks of the parallel reduction
  std::vector<float> values(size_t(dims.product()));
  for (size_t i = 0; i < values.size(); ++i) values[i] = float(i % 977) - 300.f;
  values[12345] = -1000.5f;
  values[70001] = 2000.25f;
  values[3] = std::numeric_limits<float>::quiet_NaN();
  values[60000] = std::numeric_limits<float>::infinity();
  values[60001] = -std::numeric_limits<float>::infinity();
  VolumeRenderer renderer({RenderChannel{fieldOf(dims, values), {}, std::nullopt}});
  const std::array<double, 2> range = renderer.colorRange(0);
  EXPECT_EQ(range[0], -1000.5);
  EXPECT_EQ(range[1], 2000.25);
}

TEST(ColorRange, IsZeroToOneWithoutAFiniteValue) {
  VolumeRenderer renderer({RenderChannel{fieldOf({2, 2, 1}, std::vector<float>(4, std::nanf(""))), {}, std::nullopt}});
  EXPECT_EQ(renderer.colorRange(0), (std::array<double, 2>{0, 1}));
}

TEST(ColorRange, TheColoringsRangeAndTheFallbackComeFirst) {
  auto field = fieldOf({2, 2, 1}, {1, 2, 3, 4});
  RenderChannel withRange{field, {}, std::array<double, 2>{-5, 5}};
  withRange.coloring.range = std::array<double, 2>{10, 20};
  RenderChannel withFallback{field, {}, std::array<double, 2>{-5, 5}};
  VolumeRenderer renderer({withRange, withFallback});
  EXPECT_EQ(renderer.colorRange(0), (std::array<double, 2>{10, 20}));
  EXPECT_EQ(renderer.colorRange(1), (std::array<double, 2>{-5, 5}));
}

}  // namespace
}  // namespace fathom
