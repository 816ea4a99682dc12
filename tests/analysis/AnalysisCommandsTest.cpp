// The histogram, isovalues and autotf commands end to end, on synthetic volumes written as NRRD.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "SyntheticVolumes.h"
#include "fathom/io/VolumeIO.h"
#include "fathom/document/TransferFunction.h"
#include "fathom/image/Image.h"

namespace fathom {
namespace {

std::filesystem::path writeBalls(const std::string& name) {
  auto directory = test::temporaryDirectory(name);
  auto path = directory / "balls.nrrd";
  Volume balls = test::makeBalls({48, 48, 48}, 10, {{23.3, 24.1, 22.7, 18.3, 90}, {24.6, 23.2, 24.4, 8.7, 100}}, 1.5, 4);
  writeVolume(balls, path);
  return path;
}

TEST(IsovaluesCommand, JsonHasTheDocumentedShape) {
  auto path = writeBalls("isovalues-json");
  std::string out, err;
  ASSERT_EQ(test::runFathom("isovalues '" + path.string() + "' --sigma 1,1.5 --json", &out, &err), 0) << err;
  nlohmann::json json = nlohmann::json::parse(out);
  ASSERT_TRUE(json.contains("scales"));
  ASSERT_EQ(json["scales"].size(), 2u);
  EXPECT_EQ(json["scales"][0]["sigma"], 1.0);
  EXPECT_EQ(json["scales"][1]["sigma"], 1.5);
  for (const auto& scale : json["scales"]) {
    ASSERT_TRUE(scale["threshold"].is_number());
    ASSERT_TRUE(scale["peaks"].is_array());
    ASSERT_GE(scale["peaks"].size(), 2u);
    double previous = INFINITY;
    for (const auto& peak : scale["peaks"]) {
      for (const char* key : {"value", "prominence", "count", "low", "high"}) ASSERT_TRUE(peak[key].is_number()) << key;
      EXPECT_LE(peak["prominence"].get<double>(), previous);  // ordered by prominence
      previous = peak["prominence"].get<double>();
      EXPECT_LE(peak["low"].get<double>(), peak["value"].get<double>());
      EXPECT_GE(peak["high"].get<double>(), peak["value"].get<double>());
    }
    // The two true boundaries (55 and 150, contrasts 90 and 100) are the top two.
    std::vector<double> top{scale["peaks"][0]["value"], scale["peaks"][1]["value"]};
    std::sort(top.begin(), top.end());
    EXPECT_NEAR(top[0], 55, 9) << scale.dump();
    EXPECT_NEAR(top[1], 150, 10) << scale.dump();
  }
  EXPECT_TRUE(json["persistent"].is_array());
}

TEST(IsovaluesCommand, TextTablesPerSlabAndErrors) {
  auto path = writeBalls("isovalues-text");
  std::string out, err;
  ASSERT_EQ(test::runFathom("isovalues '" + path.string() + "' --sigma 1,2 --per-slab 3", &out, &err), 0) << err;
  EXPECT_NE(out.find("multiscale"), std::string::npos);
  EXPECT_NE(out.find("per slab"), std::string::npos);
  EXPECT_NE(out.find("iso-value"), std::string::npos);
  std::string json;
  ASSERT_EQ(test::runFathom("isovalues '" + path.string() + "' --per-slab 3 --json", &json, &err), 0) << err;
  EXPECT_EQ(nlohmann::json::parse(json)["slabs"].size(), 3u);
  EXPECT_EQ(test::runFathom("isovalues '" + path.string() + "' --gradient-threshold 1 --gradient-quantile 0.5", &out, &err), 2);
  EXPECT_EQ(test::runFathom("isovalues '" + path.string() + "' --channel 3", &out, &err), 2);
  EXPECT_NE(err.find("channel"), std::string::npos);
}

TEST(IsovaluesCommand, PlotIsWrittenAndNotReplacedWithoutForce) {
  auto path = writeBalls("isovalues-plot");
  auto plot = path.parent_path() / "boundary.png";
  std::string out, err;
  ASSERT_EQ(test::runFathom("isovalues '" + path.string() + "' --plot '" + plot.string() + "'", &out, &err), 0) << err;
  EXPECT_GT(std::filesystem::file_size(plot), 1000u);
  EXPECT_EQ(test::runFathom("isovalues '" + path.string() + "' --plot '" + plot.string() + "'", &out, &err), 2);
  EXPECT_EQ(test::runFathom("isovalues '" + path.string() + "' --plot '" + plot.string() + "' --force", &out, &err), 0);
}

TEST(HistogramCommand, WritesEveryFormat) {
  auto path = writeBalls("histogram");
  std::string out, err;
  for (const char* extension : {".png", ".svg", ".csv", ".json"}) {
    auto target = path.parent_path() / (std::string("histogram") + extension);
    ASSERT_EQ(test::runFathom("histogram '" + path.string() + "' --bins 64 --log -o '" + target.string() + "'", &out, &err), 0)
        << extension << ": " << err;
    EXPECT_GT(std::filesystem::file_size(target), 100u) << extension;
  }
  std::ifstream csv(path.parent_path() / "histogram.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 65);
  ASSERT_EQ(test::runFathom("histogram '" + path.string() + "'", &out, &err), 0) << err;
  EXPECT_NE(out.find("peaks"), std::string::npos);
  EXPECT_EQ(test::runFathom("histogram '" + path.string() + "' -o '" + (path.parent_path() / "x.bmp").string() + "'", &out, &err), 2);
}

TEST(HistogramCommand, ThroughAChainOfSteps) {
  auto path = writeBalls("histogram-steps");
  auto target = path.parent_path() / "thresholded.json";
  std::string out, err;
  // intensity_map 0 -> 0, 300 -> 1 (constant outside) puts every value into [0, 1]: the
  // histogram's range must follow the chain's output, not the source's (about -7 .. 214).
  ASSERT_EQ(test::runFathom("histogram '" + path.string() + "' --step 'intensity_map:points=0:0;300:1' -o '" +
                                target.string() + "'",
                            &out, &err), 0)
      << err;
  std::ifstream stream(target);
  nlohmann::json json = nlohmann::json::parse(stream);
  EXPECT_GE(json["low"].get<double>(), -1e-6);
  EXPECT_LE(json["high"].get<double>(), 1 + 1e-6);
  EXPECT_GT(json["high"].get<double>(), 0.5);
  EXPECT_EQ(test::runFathom("histogram '" + path.string() + "' --step 'nosuchop'", &out, &err), 2);
}

TEST(AutotfCommand, WritesAValidDocumentAroundTheIsovalues) {
  auto path = writeBalls("autotf");
  auto tf = path.parent_path() / "tf.json";
  std::string out, err;
  ASSERT_EQ(test::runFathom("autotf '" + path.string() + "' -o '" + tf.string() + "'", &out, &err), 0) << err;
  TransferFunction document = readTransferFunction(tf);
  ASSERT_EQ(document.steps.size(), 1u);
  EXPECT_EQ(document.steps[0].op, "intensity_map");
  const auto& layers = document.coloring["layers"];
  ASSERT_GE(layers.size(), 2u);
  EXPECT_EQ(test::runFathom("autotf '" + path.string() + "' -o '" + tf.string() + "'", &out, &err), 2);  // exists
  ASSERT_EQ(test::runFathom("autotf '" + path.string() + "' -o '" + tf.string() + "' --peaks 1 --force", &out, &err), 0) << err;
  EXPECT_EQ(readTransferFunction(tf).coloring["layers"].size(), 1u);
  EXPECT_EQ(test::runFathom("autotf '" + path.string() + "' -o '" + tf.string() + "' --peaks 40 --force", &out, &err), 2);
}

// The check on the CT head: autotf, then render, with no number chosen by hand. The
// picture must show the surfaces (enough of it is not background) and both the skin (the
// skin-toned layer: warm pixels) and the bone (the bone-white layer: bright, neutral pixels) as
// separate surfaces, not one of them hiding the other.
TEST(AutotfCommand, RenderingTheCtHeadShowsSkinAndBone) {
  FATHOM_REQUIRE_SHARED(head, "vtk-headsq-quarter/quarter.nhdr");
  auto directory = test::temporaryDirectory("autotf-head");
  auto tf = directory / "head.json", picture = directory / "head.png";
  std::string out, err;
  ASSERT_EQ(test::runFathom("autotf '" + head.string() + "' -o '" + tf.string() + "'", &out, &err), 0) << err;
  ASSERT_EQ(test::runFathom("render '" + head.string() + "' --tf '" + tf.string() + "' --size 200x200 -o '" +
                                picture.string() + "'",
                            &out, &err),
            0)
      << err;
  Image image = readPng(picture);
  int64_t foreground = 0, warm = 0, bright = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = image.pixel(x, y);
      double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
      if (std::max({r, g, b}) > 0.05) ++foreground;
      if (r - b > 0.15 && r > 0.35) ++warm;                          // skin tone, shaded
      if (std::fabs(r - b) < 0.08 && (r + g + b) / 3 > 0.55) ++bright;  // bone white, lit
    }
  const double pixels = double(image.width) * image.height;
  EXPECT_GT(foreground / pixels, 0.2);
  EXPECT_GT(warm / pixels, 0.02) << "no skin";
  EXPECT_GT(bright / pixels, 0.005) << "no bone";
}

}  // namespace
}  // namespace fathom
