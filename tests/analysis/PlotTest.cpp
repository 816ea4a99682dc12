#include "fathom/analysis/HistogramPlot.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fathom/image/BitmapFont.h"
#include "fathom/analysis/IsovaluePersistence.h"

namespace fathom {
namespace {

HistogramPlot samplePlot() {
  HistogramPlot plot;
  plot.title = "sample";
  plot.bars.low = 0;
  plot.bars.high = 255;
  plot.bars.counts.assign(51, 0.0);
  for (int bin = 0; bin < 51; ++bin) plot.bars.counts[size_t(bin)] = 100.0 * std::exp(-0.5 * (bin - 20) * (bin - 20) / 9.0);
  plot.line = plot.bars;
  plot.markers.push_back({102.5, "#1: 102.5", std::array<double, 2>{90, 115}});
  return plot;
}

TEST(Plot, NiceTicksAreRoundNumbers) {
  EXPECT_EQ(niceTicks(0, 255, 8), (std::vector<double>{0, 50, 100, 150, 200, 250}));  // raw step 31.9 -> 50
  EXPECT_EQ(niceTicks(-0.5, 3926.5, 8), (std::vector<double>{0, 500, 1000, 1500, 2000, 2500, 3000, 3500}));
  std::vector<double> small = niceTicks(0, 1, 5);  // step 0.2
  ASSERT_EQ(small.size(), 6u);
  EXPECT_NEAR(small[3], 0.6, 1e-12);
  EXPECT_EQ(formatTick(0.6000000001, 0.2), "0.6");
  EXPECT_EQ(formatTick(1500, 500), "1500");
}

TEST(Plot, PngHasAxesBarsAndLabels) {
  Image image = renderPlotPng(samplePlot());
  ASSERT_EQ(image.width, 900);
  ASSERT_EQ(image.height, 520);
  auto isColor = [&](int x, int y, uint32_t rgb) {
    const uint8_t* pixel = image.pixel(x, y);
    return pixel[0] == (rgb >> 16 & 255) && pixel[1] == (rgb >> 8 & 255) && pixel[2] == (rgb & 255);
  };
  int barPixels = 0, markerPixels = 0, axisPixels = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      barPixels += isColor(x, y, 0x6f9fd8);
      markerPixels += isColor(x, y, 0x1b7a3a);
      axisPixels += isColor(x, y, 0x202020);
    }
  EXPECT_GT(barPixels, 2000);    // the bell of bars
  EXPECT_GT(markerPixels, 100);  // dashed line and label text
  EXPECT_GT(axisPixels, 1500);   // axes, ticks, tick labels, titles
  // The x axis runs along the bottom of the plot area.
  EXPECT_TRUE(isColor(450, 520 - 58, 0x202020));
}

TEST(Plot, SvgUsesRealTextAndCsvJsonHoldTheNumbers) {
  HistogramPlot plot = samplePlot();
  std::string svg = renderPlotSvg(plot);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find(">#1: 102.5</text>"), std::string::npos);
  EXPECT_NE(svg.find(">intensity</text>"), std::string::npos);
  EXPECT_NE(svg.find(">250</text>"), std::string::npos);
  std::string csv = histogramCsv(plot);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 52);  // header + 51 bins
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "bin_low,bin_high,center,count,smoothed");
  nlohmann::json json = nlohmann::json::parse(histogramJson(plot));
  EXPECT_EQ(json["bins"], 51);
  EXPECT_EQ(json["counts"].size(), 51u);
  EXPECT_EQ(json["peaks"][0]["value"], 102.5);
}

TEST(Plot, FontDrawsKnownGlyphs) {
  // '1' has a vertical stem in the middle column on rows 1..5.
  const uint8_t* one = glyphRows('1');
  for (int row = 1; row <= 5; ++row) EXPECT_TRUE(one[row] & 0x04);
  EXPECT_EQ(glyphRows('a'), glyphRows('A'));  // lower case drawn as capitals
  Image image(40, 10, 0xffffffff);
  drawText(image, 1, 1, "10", 0x000000ff);
  int dark = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 40; ++x) dark += image.pixel(x, y)[0] == 0;
  EXPECT_GT(dark, 15);
  EXPECT_EQ(textWidth("10"), 11);
}

TEST(Persistence, GroupsPeaksAcrossScales) {
  ScaleIsovalues fine, coarse;
  fine.peaks = {{55, 10, 1, 50, 60}, {150, 8, 1, 145, 155}, {20, 1, 1, 18, 22}};
  coarse.peaks = {{152, 9, 1, 145, 158}, {57, 7, 1, 50, 62}};
  std::vector<PersistentIsovalue> groups = persistentIsovalues({fine, coarse}, 5);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0].scales, 2);
  EXPECT_EQ(groups[1].scales, 2);
  EXPECT_EQ(groups[2].scales, 1);
  EXPECT_NEAR(groups[2].value, 20, 1e-12);
  // 55 and 57 form one group (ranks 1 and 2), 150 and 152 another.
  bool found = false;
  for (const auto& group : groups)
    if (std::abs(group.value - 56) < 1e-9) {
      found = true;
      EXPECT_EQ(group.rank[0], 0);
      EXPECT_EQ(group.rank[1], 1);
    }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace fathom
