#include <gtest/gtest.h>

#include "RenderTestSupport.h"
#include "fathom/core/Error.h"
#include "ImageCompare.h"
#include "fathom/render/VolumeRenderer.h"

namespace fathom {
namespace {

Image renderAsymmetric(double azimuth) {
  // An L-shaped object: its views from the front and the side differ.
  Volume volume = test::makeVolume({32, 32, 32}, [](int64_t x, int64_t y, int64_t z) {
    return (x < 8 && z < 28) || (z < 8 && x < 28) ? 1.0 : 0.0;
  });
  ColoringSettings coloring;
  RenderSettings settings;
  settings.view.azimuth = azimuth;
  settings.view.width = settings.view.height = 96;
  return renderField(test::denseField(volume), coloring, settings);
}

TEST(ImageCompare, IdenticalImagesAreIdentical) {
  Image image = renderAsymmetric(30);
  ImageDifference difference = compareImages(image, renderAsymmetric(30));
  EXPECT_EQ(difference.maxChannelDifference, 0);
  EXPECT_DOUBLE_EQ(difference.ssim, 1.0);
}

// The comparator must tell different pictures apart, or every image test would pass vacuously.
TEST(ImageCompare, TellsDifferentImagesApart) {
  ImageDifference difference = compareImages(renderAsymmetric(30), renderAsymmetric(120));
  EXPECT_GT(difference.maxChannelDifference, 64);
  EXPECT_LT(difference.ssim, 0.9);
  // A faint change stays similar but not identical.
  Image image = renderAsymmetric(30), brighter = image;
  for (size_t index = 0; index < brighter.rgba.size(); index += 4) brighter.rgba[index] = uint8_t(std::min(255, brighter.rgba[index] + 1));
  ImageDifference faint = compareImages(image, brighter);
  EXPECT_EQ(faint.maxChannelDifference, 1);
  EXPECT_GT(faint.ssim, 0.99);
  EXPECT_THROW(compareImages(image, Image(10, 10)), ParameterError);
}

}  // namespace
}  // namespace fathom
