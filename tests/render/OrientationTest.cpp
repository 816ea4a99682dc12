// The renderer orients a volume by its direction cosines: a volume whose index x axis points
// along world +y (a 90 degree turn about z) looks, from azimuth 0, exactly as the same voxels in
// index axes look from azimuth -90; and differently from its index-axes view at azimuth 0 (the
// object is asymmetric, so the test cannot pass by accident).
#include <gtest/gtest.h>

#include "RenderTestSupport.h"
#include "ImageCompare.h"
#include "fathom/render/VolumeRenderer.h"

namespace fathom {
namespace {

Image renderL(bool turned, bool orientation, double azimuth) {
  Volume volume = test::makeVolume({32, 24, 20}, [](int64_t x, int64_t y, int64_t z) {
    return (x < 8 && z < 16) || (z < 6 && y < 18) ? 1.0 : 0.0;  // an L with a foot along y
  });
  Grid grid = volume.grid();
  grid.spacing = {1.0, 1.5, 1.0};
  if (turned) grid.direction = {0, -1, 0, 1, 0, 0, 0, 0, 1};  // index x -> world +y, index y -> world -x
  auto values = std::make_shared<std::vector<float>>(volume.channel(0).begin(), volume.channel(0).end());
  auto field = std::make_shared<DenseField>(grid, values, 8);
  ColoringSettings coloring;
  RenderSettings settings;
  settings.view.azimuth = azimuth;
  settings.view.elevation = 25;
  settings.view.width = settings.view.height = 80;
  settings.orientation = orientation;
  return renderField(field, coloring, settings);
}

TEST(Orientation, DirectionCosinesTurnTheVolume) {
  Image oriented = renderL(true, true, 0);
  EXPECT_LE(compareImages(oriented, renderL(false, false, -90)).maxChannelDifference, 1);
  EXPECT_LE(compareImages(oriented, renderL(true, false, -90)).maxChannelDifference, 1);
  EXPECT_GT(compareImages(oriented, renderL(true, false, 0)).maxChannelDifference, 64);
}

}  // namespace
}  // namespace fathom
