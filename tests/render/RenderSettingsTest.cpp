#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <functional>

#include "fathom/core/Error.h"
#include "fathom/render/RenderSettings.h"

namespace fathom {
namespace {

using json = nlohmann::json;

std::string errorOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const ParameterError& error) {
    return error.what();
  }
  return "";
}

TEST(RenderSettings, RejectsUnknownKeysWithTheirPath) {
  EXPECT_EQ(errorOf([] { coloringSettingsTable().read(json{{"colormap", "viridis"}, {"shinyness", 3}}, "/coloring"); })
                .rfind("/coloring/shinyness: unknown key", 0),
            0u);
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json{{"view", {{"azimut", 3}}}}, "/render"); }).rfind("/render/view/azimut:", 0),
            0u);
}

TEST(RenderSettings, RejectsBadValuesWithTheirPath) {
  EXPECT_EQ(errorOf([] { coloringSettingsTable().read(json{{"shininess", 0}}, "/coloring"); }), "/coloring/shininess: must be > 0");
  EXPECT_EQ(errorOf([] { coloringSettingsTable().read(json{{"colormap", "nope"}}, "/coloring"); }).rfind("/coloring/colormap:", 0), 0u);
  EXPECT_EQ(errorOf([] { coloringSettingsTable().read(json{{"range", {5, 1}}}, "/coloring"); }), "/coloring/range: needs low < high");
  EXPECT_EQ(errorOf([] { coloringSettingsTable().read(json{{"opacity_points", {{0, 0}, {1, 2}}}}, "/c"); }),
            "/c/opacity_points/1/1: must be between 0 and 1");
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json{{"mode", "volume"}}, "/render"); }).rfind("/render/mode: unknown mode", 0), 0u);
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json{{"sample_distance", -1}}, "/render"); }),
            "/render/sample_distance: must be between 0.01 and 100 smallest voxel spacings");
  // A vanishing distance made rays of unbounded length: the render ran without end.
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json{{"sample_distance", 1e-9}}, "/render"); }),
            "/render/sample_distance: must be between 0.01 and 100 smallest voxel spacings");
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json{{"view", {{"zoom", 1e-300}}}}, "/render"); }),
            "/render/view/zoom: must be between 0.001 and 10000");
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json{{"view", {{"width", 2.5}}}}, "/render"); }),
            "/render/view/width: must be an integer from 1 to 16384");
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json{{"background", "mauve"}}, "/render"); }).rfind("/render/background:", 0), 0u);
  EXPECT_EQ(errorOf([] { renderSettingsTable().read(json::array(), "/render"); }), "/render: must be an object");
}

TEST(RenderSettings, ReadsWhatItWrites) {
  ColoringSettings coloring;
  coloring.colormap = "magma";
  coloring.range = std::array<double, 2>{10, 90};
  coloring.opacityPoints = {{10, 0}, {90, 0.5}};
  coloring.layers = {ColorLayer{1, 2, 3, {0.5, 0.25, 1}, 0.75}};
  coloring.shading = false;
  coloring.shininess = 12;
  ColoringSettings back = coloringSettingsTable().read(coloringSettingsTable().write(coloring), "/coloring");
  EXPECT_EQ(back.colormap, "magma");
  EXPECT_EQ(back.range, coloring.range);
  EXPECT_EQ(back.opacityPoints, coloring.opacityPoints);
  ASSERT_EQ(back.layers.size(), 1u);
  EXPECT_EQ(back.layers[0].color, coloring.layers[0].color);
  EXPECT_FALSE(back.shading);
  EXPECT_EQ(back.shininess, 12);

  RenderSettings settings;
  settings.mode = "iso";
  settings.isoValues = {3, 4};
  settings.view.azimuth = 75;
  settings.view.perspective = false;
  settings.view.width = 320;
  settings.background = {1, 1, 1, 1};
  settings.crop = std::array<double, 6>{0, 1, 0, 2, 0, 3};
  settings.clipPlanes = {{1, 0, 0, -5}};
  RenderSettings again = renderSettingsTable().read(renderSettingsTable().write(settings), "/render");
  EXPECT_EQ(again.mode, "iso");
  EXPECT_EQ(again.isoValues, settings.isoValues);
  EXPECT_EQ(again.view.azimuth, 75);
  EXPECT_FALSE(again.view.perspective);
  EXPECT_EQ(again.view.width, 320);
  EXPECT_EQ(again.background, settings.background);
  EXPECT_EQ(again.crop, settings.crop);
  EXPECT_EQ(again.clipPlanes, settings.clipPlanes);
  EXPECT_EQ(renderSettingsTable().read(json{{"background", "#ff8000"}}, "/r").background[1], 128.0 / 255);
}

}  // namespace
}  // namespace fathom
