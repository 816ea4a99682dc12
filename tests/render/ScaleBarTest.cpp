// The scale bar's length against the camera's geometry, worked out by hand.
#include <gtest/gtest.h>

#include "fathom/render/ScaleBar.h"

namespace fathom {
namespace {

TEST(ScaleBar, LengthIsRoundAndAboutAFifthOfTheImage) {
  EXPECT_DOUBLE_EQ(scaleBarLength(0.1, 500), 10);   // a fifth is 10
  EXPECT_DOUBLE_EQ(scaleBarLength(0.1, 400), 5);    // 8 -> 5
  EXPECT_DOUBLE_EQ(scaleBarLength(0.013, 512), 1);  // 1.33 -> 1
  EXPECT_DOUBLE_EQ(scaleBarLength(3, 512), 200);    // 307 -> 200
  EXPECT_EQ(scaleBarLength(0, 512), 0);
}

TEST(ScaleBar, PixelSizeOfAnOrthographicViewIsTheSphereOverTheImage) {
  // A 100 x 100 x 100 box of spacing 0.5 is 50 units wide: its bounding sphere's diameter is
  // 50 * sqrt(3), and at zoom 1 it just fits the shorter side of a 400 x 200 image.
  Grid grid;
  grid.dims = {100, 100, 100};
  grid.spacing = {0.5, 0.5, 0.5};
  RenderSettings settings;
  settings.view.perspective = false;
  settings.view.width = 400;
  settings.view.height = 200;
  EXPECT_NEAR(centerPixelSize(settings, grid), 50 * std::sqrt(3.0) / 200, 1e-9);
  settings.view.zoom = 2;
  EXPECT_NEAR(centerPixelSize(settings, grid), 50 * std::sqrt(3.0) / 400, 1e-9);
}

TEST(ScaleBar, DrawsAWhiteBarOfThatLengthAtTheBottomRight) {
  Image image(300, 200, 0x000000ff);
  drawScaleBar(image, 0.2, "mm", false);  // a fifth is 12 mm -> 10 mm = 50 pixels
  int white = 0;
  const int row = 200 - 10 - 1;
  for (int x = 0; x < 300; ++x) white += image.pixel(x, row)[0] == 255;
  EXPECT_EQ(white, 50);
  EXPECT_EQ(image.pixel(300 - 10 - 1, row)[0], 255);
  EXPECT_EQ(image.pixel(300 - 10 - 50 - 2, row)[0], 0);
}

}  // namespace
}  // namespace fathom
