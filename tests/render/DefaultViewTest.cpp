// The first view of a volume when the document gives none.
#include <gtest/gtest.h>

#include "TestData.h"
#include "fathom/scene/DefaultView.h"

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

}  // namespace
}  // namespace fathom
