#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "OpsTestSupport.h"
#include "fathom/core/Error.h"

namespace fathom {
using namespace fathom::test;

namespace {
Volume rampVolume() {  // values 0..99 over a 10x10x1 volume
  return makeVolume({10, 10, 1}, [](int64_t x, int64_t y, int64_t) { return double(x + 10 * y); });
}
// Every pointwise op must agree with its own table on all floats, including the neighbors of its
// breakpoints, so that the engine may fold tables instead of calling mapValue.
void expectTableMatchesMapValue(const Operation& op, std::vector<float> probes) {
  IntensityTable table = op.intensityTable();
  for (float probe : std::vector<float>(probes)) {
    probes.push_back(std::nextafter(probe, -1e30f));
    probes.push_back(std::nextafter(probe, 1e30f));
  }
  for (float probe : probes) EXPECT_EQ(table.apply(probe), op.mapValue(probe)) << op.info().name << " at " << probe;
}
}  // namespace

// compute() runs specialized row loops (two points, up to 16, more); each must give exactly
// mapValue's floats, including at breakpoints, duplicates (jumps), outside and NaN.
TEST(PointwiseOps, ComputeEqualsMapValueForEveryVoxel) {
  std::vector<float> probes{0.0f, 0.1f, 0.25f, 0.5f, 0.5f, 0.75f, 0.9f, 1.0f, -3.0f, 7.0f, std::nanf("")};
  std::mt19937 generator(17);
  std::uniform_real_distribution<float> distribution(-0.2f, 1.2f);
  while (probes.size() < 4096) probes.push_back(distribution(generator));
  for (float probe : std::vector<float>(probes.begin(), probes.begin() + 10))
    probes.push_back(std::nextafter(probe, 2.0f)), probes.push_back(std::nextafter(probe, -2.0f));
  const int64_t count = int64_t(probes.size());
  Volume volume = makeVolume({count, 1, 1}, [&](int64_t x, int64_t, int64_t) { return probes[size_t(x)]; });
  std::vector<std::pair<std::string, ParamMap>> cases{
      {"intensity_map", {{"points", ControlPoints{{0.25, 1}}}}},
      {"intensity_map", {{"points", ControlPoints{{0.1, 0.9}, {0.9, 0.2}}}}},
      {"intensity_map", {{"points", ControlPoints{{0.1, 0.9}, {0.5, 0.0}, {0.5, 1.0}, {0.75, 0.3}, {1.0, 0.6}}}}},
      {"window", {{"low", 0.25}, {"high", 0.75}}},
      {"threshold", {{"low", 0.1}, {"high", 0.9}}},
      {"equalize", {{"bins", 1000.0}}}};
  ControlPoints many;
  for (int index = 0; index < 16; ++index) many.push_back({index / 15.0, (index * 7 % 5) / 4.0});
  cases.push_back({"intensity_map", {{"points", many}}});
  for (auto& [name, params] : cases) {
    auto op = makeOp(name, params, volume);
    auto result = computeWhole(*op, volume);
    for (size_t index = 0; index < probes.size(); ++index) {
      float expected = op->mapValue(probes[index]);
      if (std::isnan(expected)) EXPECT_TRUE(std::isnan(result[index])) << name;
      else EXPECT_EQ(result[index], expected) << name << " at " << probes[index];
    }
  }
}

TEST(IntensityMapOp, MapsThroughPointsAndClamps) {
  Volume volume = rampVolume();
  auto op = makeOp("intensity_map", {{"points", ControlPoints{{10, 100}, {20, 0}, {50, 30}}}}, volume);
  EXPECT_TRUE(op->isPointwise());
  auto result = computeWhole(*op, volume);
  EXPECT_FLOAT_EQ(result[0], 100);   // below the first point
  EXPECT_FLOAT_EQ(result[15], 50);   // halfway 10..20
  EXPECT_FLOAT_EQ(result[30], 10);   // a third of 20..50
  EXPECT_FLOAT_EQ(result[99], 30);   // above the last point
  expectTableMatchesMapValue(*op, {0, 10, 15, 20, 50, 60});
}

TEST(WindowOp, StretchesLowHighOntoTheSourceRange) {
  Volume volume = rampVolume();  // source range [0, 99]
  auto op = makeOp("window", {{"low", 20.0}, {"high", 40.0}}, volume);
  auto result = computeWhole(*op, volume);
  EXPECT_FLOAT_EQ(result[5], 0);
  EXPECT_FLOAT_EQ(result[20], 0);
  EXPECT_FLOAT_EQ(result[30], 49.5);
  EXPECT_FLOAT_EQ(result[40], 99);
  EXPECT_FLOAT_EQ(result[90], 99);
  expectTableMatchesMapValue(*op, {0, 20, 30, 40, 99});
}

TEST(ThresholdOp, ReplacesValuesOutsideByTheSourceMinimum) {
  Volume volume = makeVolume({10, 1, 1}, [](int64_t x, int64_t, int64_t) { return double(x) - 2.0; });  // -2..7
  auto op = makeOp("threshold", {{"low", 1.0}, {"high", 4.5}}, volume);
  auto result = computeWhole(*op, volume);
  std::vector<float> expected{-2, -2, -2, 1, 2, 3, 4, -2, -2, -2};
  EXPECT_EQ(result, expected);
  expectTableMatchesMapValue(*op, {-2, 0.999f, 1, 4.5f, 4.49f, 5, 7});
  // Bounds that are not floats: 0.1 and 0.3 lie between floats.
  auto inexact = makeOp("threshold", {{"low", 0.1}, {"high", 0.3}}, volume);
  expectTableMatchesMapValue(*inexact, {0.1f, 0.3f, 0.2f, 0.0f, -2.0f});
  EXPECT_EQ(inexact->mapValue(0.1f), 0.1f >= 0.1 ? 0.1f : -2.0f);
}

TEST(EqualizeOp, MapsThroughTheCdfOfTheWholeInput) {
  // 4 bins over [0, 4] with 1, 1, 2, 4 voxels: the CDF at the bin centers 0.5, 1.5, 2.5, 3.5 is
  // 1/8, 2/8, 4/8, 8/8, so T = 4 * CDF there, linear in between and constant outside.
  std::vector<float> values{0, 1, 2, 2, 3, 3, 3, 4};
  Volume volume = makeVolume({8, 1, 1}, [&](int64_t x, int64_t, int64_t) { return values[size_t(x)]; });
  auto op = makeOp("equalize", {{"bins", 4.0}}, volume);
  EXPECT_TRUE(op->needsWholeInput());
  auto result = computeWhole(*op, volume);
  // 0 is below the first center -> 0.5; 1 is halfway 0.5..1.5 -> (0.5 + 1)/2; 2 -> (1 + 2)/2;
  // 3 -> (2 + 4)/2; 4 above the last center -> 4.
  std::vector<float> expected{0.5f, 0.75f, 1.5f, 1.5f, 3, 3, 3, 4};
  for (size_t index = 0; index < values.size(); ++index) EXPECT_FLOAT_EQ(result[index], expected[index]) << index;
  expectTableMatchesMapValue(*op, {0, 0.5f, 1, 2, 3, 4});
}

TEST(EqualizeOp, ConstantInputStaysConstant) {
  Volume volume = makeVolume({4, 4, 4}, [](int64_t, int64_t, int64_t) { return 7.0; });
  auto op = makeOp("equalize", {}, volume);
  auto result = computeWhole(*op, volume);
  for (float value : result) EXPECT_EQ(value, 7.0f);
}

TEST(EqualizeOp, ComputeBeforePrepareIsAnError) {
  Volume volume = rampVolume();
  auto op = makeOp("equalize", {}, volume);
  std::vector<float> out(size_t(volume.voxelCount()));
  EXPECT_THROW(op->compute(asConst(volume.block(0)), Block{volume.grid().bounds(), out.data()}), Error);
}

}  // namespace fathom

namespace fathom {
namespace {

// Parameters at the edge of their ranges must not turn a volume into NaN: a sigma whose square
// underflows is the identity, and so is a conductance so small that nothing flows (to within
// diffusion's exp approximation, whose smallest result is about 1e-38).
TEST(VanishingParameters, LeaveTheVolumeAsItIs) {
  Volume volume = test::makeVolume({12, 10, 8}, [](int64_t x, int64_t y, int64_t z) { return double((x * 7 + y * 3 + z) % 11); });
  for (const auto& [name, params] : std::vector<std::pair<std::string, ParamMap>>{
           {"gaussian", {{"sigma", 1e-300}}},
           {"diffusion", {{"conductance", 1e-300}}},
           {"diffusion", {{"conductance", 1e-30}, {"function", std::string("quadratic")}}}}) {
    auto op = test::makeOp(name, params, volume);
    std::vector<float> result = test::computeWhole(*op, volume);
    std::span<const float> input = volume.channel(0);
    for (size_t index = 0; index < result.size(); ++index)
      ASSERT_NEAR(result[index], input[index], 1e-30) << name << " at " << index;
  }
}

}  // namespace
}  // namespace fathom
