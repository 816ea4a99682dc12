// NaN and infinite values (a file's NaN voxels, an overflowing rescale slope) must not crash any
// render mode or a slice: a NaN takes the colormap's low end, like the background, and a
// volume that is NaN everywhere renders as the background.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "RenderTestSupport.h"
#include "fathom/render/RenderMode.h"
#include "fathom/render/SliceRenderer.h"
#include "fathom/render/VolumeRenderer.h"

namespace fathom {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Volume withNonFinite(bool everywhere) {
  return test::makeVolume({24, 24, 24}, [&](int64_t x, int64_t y, int64_t z) -> double {
    if (everywhere) return kNaN;
    if (x > 4 && x < 10 && y > 4 && y < 10 && z > 4 && z < 10) return kNaN;
    if (x == 12 && y == 12) return z % 2 ? kInf : -kInf;
    return double(x + y + z);
  });
}

TEST(NonFiniteValues, EveryModeRendersWithoutCrashing) {
  for (bool everywhere : {false, true}) {
    Volume volume = withNonFinite(everywhere);
    for (const RenderModeInfo& info : renderModes()) {
      ColoringSettings coloring;
      coloring.range = std::array<double, 2>{0, 70};
      RenderSettings settings;
      settings.mode = std::string(info.name);
      settings.isoValues = {30};
      settings.view.width = settings.view.height = 32;
      VolumeRenderer renderer({{test::denseField(volume), coloring, std::nullopt}});
      Image image = renderer.render(settings);
      ASSERT_EQ(image.width, 32) << info.name;
      if (everywhere) {  // nothing but NaN: the black background, in every mode
        for (size_t index = 0; index < image.rgba.size(); index += 4)
          ASSERT_EQ(image.rgba[index] + image.rgba[index + 1] + image.rgba[index + 2], 0) << info.name << " pixel " << index / 4;
      }
    }
  }
}

TEST(NonFiniteValues, SlicesShowNaNAsTheLowEnd) {
  Volume volume = withNonFinite(false);
  auto field = test::denseField(volume);
  ColoringSettings coloring;
  Image image = renderSlice(*field, coloring, {0, 70}, 2, 7);
  // Voxel (7, 7) is NaN: the grey map's low end, black; (20, 20) is 47 of 70. Whichever way the
  // slice is shown, both corners' neighborhoods sit on the diagonal.
  ASSERT_EQ(image.width, 24);
  const bool flipped = image.pixel(7, 7)[0] != 0;
  const int nanRow = flipped ? image.height - 1 - 7 : 7, brightRow = flipped ? image.height - 1 - 20 : 20;
  EXPECT_EQ(image.pixel(7, nanRow)[0], 0);
  EXPECT_GT(image.pixel(20, brightRow)[0], 100);
}

}  // namespace
}  // namespace fathom
