// The first view of a volume when the document gives none.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "TestData.h"
#include "fathom/document/TransferFunction.h"
#include "fathom/render/VolumeRenderer.h"
#include "fathom/scene/ChannelDisplays.h"
#include "fathom/scene/ContentBox.h"
#include "fathom/scene/DefaultView.h"
#include "fathom/scene/RenderScene.h"

namespace fathom {
namespace {

Volume oriented(const std::string& space, Index3 dims = {20, 20, 20}, Vec3 spacing = {1, 1, 1}) {
  Volume volume = test::makeVolume(dims, [](int64_t, int64_t, int64_t) { return 0.0; }, spacing);
  if (!space.empty()) {
    volume.grid().direction = {1, 0, 0, 0, 0.96, 0.28, 0, -0.28, 0.96};  // tilted, as a CT gantry
    volume.metadata["space"] = space;
  }
  return volume;
}

TEST(DefaultView, APatientFacesTheCamera) {
  // The camera looks along +y at azimuth 0: anterior is +y in RAS, -y in LPS.
  EXPECT_EQ(defaultView(oriented("RAS")).azimuth, 150);
  EXPECT_EQ(defaultView(oriented("LPS")).azimuth, -30);
  EXPECT_EQ(defaultView(oriented("")).azimuth, ViewSettings{}.azimuth);
  // An axial scan (identity direction) is in patient space too.
  Volume axial = test::makeVolume({20, 20, 20}, [](int64_t, int64_t, int64_t) { return 0.0; });
  axial.metadata["space"] = "LPS";
  EXPECT_EQ(defaultView(axial).azimuth, -30);
}

TEST(DefaultView, AThinSlabIsSeenFromAbove) {
  // 25 slices of 0.4 over 147 x 137 pixels of 0.1: 10 units thick, 14 wide.
  EXPECT_EQ(defaultView(oriented("", {147, 137, 25}, {0.1, 0.1, 0.4})).elevation, ViewSettings{}.elevation);
  EXPECT_EQ(defaultView(oriented("", {147, 137, 25}, {0.2, 0.2, 0.4})).elevation, 60);
  EXPECT_EQ(defaultView(oriented("", {40, 40, 40})).elevation, ViewSettings{}.elevation);
}

TEST(DefaultView, TheDocumentsAnglesWin) {
  Volume volume = oriented("RAS");
  RenderSettings settings;
  applyDefaultView(settings, nullptr, volume);
  EXPECT_EQ(settings.view.azimuth, 150);
  RenderSettings own;
  own.view.azimuth = 10;
  applyDefaultView(own, {{"view", {{"azimuth", 10}}}}, volume);
  EXPECT_EQ(own.view.azimuth, 10);
}

// Hot pixels and scattered noise above the threshold do not make the box the whole volume.
TEST(ContentBox, IsTheObjectsBoxNotTheNoises) {
  Index3 dims{100, 80, 40};
  std::mt19937 random(5);
  Volume volume = test::makeVolume(dims, [&](int64_t x, int64_t y, int64_t z) {
    const bool block = x >= 30 && x < 50 && y >= 20 && y < 40 && z >= 10 && z < 20;
    return block ? 100.0 : (random() % 50000 == 0 ? 90.0 : 0.0);  // 1 voxel in 50000: a hot pixel
  });
  EXPECT_EQ(contentBox(volume.channel(0), dims, 50), (Box{{30, 20, 10}, {50, 40, 20}}));
  EXPECT_FALSE(contentBox(volume.channel(0), dims, 200));  // nothing above
}

// A small cell in a wide, noisy, empty field: the default view zooms until it fills the image,
// and from every side it stays inside it.
TEST(DefaultView, ZoomsToTheContentAndKeepsItInViewFromEverySide) {
  std::mt19937 random(9);
  std::normal_distribution<double> noise(100, 5);
  const Index3 dims{96, 96, 96};
  auto volume = std::make_shared<const Volume>(test::makeVolume(dims, [&](int64_t x, int64_t y, int64_t z) {
    const double r = std::sqrt(double((x - 56) * (x - 56) + (y - 44) * (y - 44) + (z - 50) * (z - 50)));
    return std::round(noise(random) + (r < 8 ? 400 : 0));
  }));
  auto displays = std::make_shared<ChannelDisplays>(volume);
  const ViewSettings view = defaultView(*volume, displays.get());
  EXPECT_GT(view.zoom, 3.0);
  EXPECT_LE(view.zoom, 8.0);
  // Nothing of interest in a volume: zoom 1.
  auto flat = std::make_shared<const Volume>(test::makeVolume(dims, [&](int64_t, int64_t, int64_t) { return std::round(noise(random)); }));
  ChannelDisplays flatDisplays(flat);
  EXPECT_NEAR(defaultView(*flat, &flatDisplays).zoom, 1.0, 1e-12);

  for (double azimuth : {0.0, 70.0, 160.0, 250.0})
    for (double elevation : {-60.0, 0.0, 45.0}) {
      RenderScene scene = makeRenderScene(volume, TransferFunction{}, {}, {}, displays);
      RenderSettings settings = scene.settings;
      settings.view.azimuth = azimuth;
      settings.view.elevation = elevation;
      settings.view.width = settings.view.height = 96;
      settings.jitter = false;
      Image image = VolumeRenderer(scene.channels).render(settings);
      int64_t lit = 0, border = 0;
      for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
          const uint8_t* pixel = image.pixel(x, y);
          if (pixel[0] + pixel[1] + pixel[2] < 60) continue;
          ++lit;
          border += x == 0 || y == 0 || x == image.width - 1 || y == image.height - 1;
        }
      EXPECT_EQ(border, 0) << "azimuth " << azimuth << ", elevation " << elevation;
      // A sphere of radius 8 in 96^3 covers 2.2% of the image at zoom 1; zoomed, three times that at
      // least (off center, the zoom leaves room for the sphere to swing round the volume's center).
      EXPECT_GT(double(lit) / double(image.width * image.height), 0.066) << "azimuth " << azimuth << ", elevation " << elevation;
    }
}

}  // namespace
}  // namespace fathom
