// The default look of a channel against stacks whose background, noise and objects are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "SyntheticMicroscopy.h"
#include "TestData.h"
#include "fathom/analysis/DisplayDefaults.h"
#include "fathom/core/Error.h"
#include "fathom/volume/Statistics.h"

namespace fathom {
namespace {

TEST(DisplayDefaults, BackgroundAndNoiseAreTheStacksOwn) {
  for (double background : {20.0, 100.0, 400.0}) {
    test::SyntheticMicroscopyOptions options;
    options.background = background;
    options.readNoise = 3;
    test::SyntheticMicroscopy stack = test::makeSyntheticMicroscopy(options);
    BackgroundEstimate estimate = estimateBackground(stack.volume.channel(0));
    // Poisson(background) plus read noise: mean `background`, deviation sqrt(background + 9).
    double noise = std::sqrt(background + 9);
    // The mode of a Poisson count is within a count of its mean.
    EXPECT_NEAR(estimate.level, background, std::max(1.5, 0.15 * noise)) << background;
    EXPECT_NEAR(estimate.noise, noise, 0.15 * noise) << background;
  }
}

// Values that are not whole numbers take the parallel selection; its median deviation must be
// the element std::nth_element puts in the middle of all the deviations, exactly.
TEST(DisplayDefaults, NoiseOfFractionalValuesIsTheExactMedianDeviation) {
  std::mt19937 random(3);
  std::normal_distribution<float> background(100.0f, 5.0f);
  std::vector<float> values(600001);
  for (float& value : values) value = background(random);
  for (size_t index = 0; index < values.size(); index += 50) values[index] += 400;  // objects
  values[7] = std::numeric_limits<float>::quiet_NaN();
  BackgroundEstimate estimate = estimateBackground(values);
  const double upTo = computeStatistics(values, {0.5}).quantiles[0];
  std::vector<float> deviations;
  for (float value : values)
    if (std::isfinite(value) && value <= upTo) deviations.push_back(float(std::fabs(value - estimate.level)));
  std::nth_element(deviations.begin(), deviations.begin() + long(deviations.size() / 2), deviations.end());
  EXPECT_DOUBLE_EQ(estimate.noise, 1.4826 * double(deviations[deviations.size() / 2]));
  EXPECT_NEAR(estimate.noise, 5.0, 0.5);
}

TEST(DisplayDefaults, AutoRangeRunsFromTheBackgroundToTheObjects) {
  test::SyntheticMicroscopy stack = test::makeSyntheticMicroscopy();
  std::span<const float> values = stack.volume.channel(0);
  DisplayDefaults defaults = displayDefaults(values, RangeRule::Auto);
  const double noise = std::sqrt(100.0 + 9);
  EXPECT_NEAR(defaults.background.level, 100, 0.15 * noise);
  EXPECT_NEAR(defaults.opacityStart, 100 + 2.5 * noise, 0.5 * noise);
  // The colormap starts where the opacity does.
  EXPECT_EQ(defaults.range[0], defaults.opacityStart);
  // The top is inside the objects' brightness (40..150 photons above the background), far above
  // the noise and far below the maximum a single noisy voxel reaches.
  EXPECT_GT(defaults.range[1], 100 + 8 * noise);
  EXPECT_LT(defaults.range[1], 100 + 155);
  // Almost no background voxel is above the opacity start; most object voxels are.
  int64_t background = 0, backgroundVisible = 0, object = 0, objectVisible = 0;
  for (size_t index = 0; index < values.size(); ++index) {
    bool visible = values[index] > defaults.opacityStart;
    if (stack.truth[0][index]) ++object, objectVisible += visible;
    else ++background, backgroundVisible += visible;
  }
  // Gaussian noise puts 0.6% above 2.5 deviations; Poisson is skewed, and puts more there.
  EXPECT_LT(double(backgroundVisible) / double(background), 0.02);
  EXPECT_GT(double(objectVisible) / double(object), 0.6);
}

TEST(DisplayDefaults, OtherRules) {
  test::SyntheticMicroscopy stack = test::makeSyntheticMicroscopy();
  std::span<const float> values = stack.volume.channel(0);
  float minimum = *std::min_element(values.begin(), values.end()), maximum = *std::max_element(values.begin(), values.end());
  DisplayDefaults minmax = displayDefaults(values, RangeRule::MinMax);
  EXPECT_EQ(minmax.range[0], minimum);
  EXPECT_EQ(minmax.range[1], maximum);
  DisplayDefaults file = displayDefaults(values, RangeRule::File, std::array{90.0, 300.0});
  EXPECT_EQ(file.range, (std::array{90.0, 300.0}));
  EXPECT_GE(file.opacityStart, 90.0);
  // Without a display range in the file, the rule falls back to auto.
  DisplayDefaults none = displayDefaults(values, RangeRule::File);
  EXPECT_EQ(none.range, displayDefaults(values, RangeRule::Auto).range);
  EXPECT_THROW(rangeRuleFromName("percentile"), ParameterError);
}

TEST(DisplayDefaults, ASingleSmallObjectIsNotDrownedInItsOwnNoise) {
  // One object of ~0.02% of the voxels: the 99.9th percentile is background noise, yet the top
  // of the range must stay well above it so the object is not painted as bright as the noise.
  test::SyntheticMicroscopyOptions options;
  options.objectsPerChannel = 1;
  test::SyntheticMicroscopy stack = test::makeSyntheticMicroscopy(options);
  DisplayDefaults defaults = displayDefaults(stack.volume.channel(0), RangeRule::Auto);
  EXPECT_GE(defaults.range[1], defaults.background.level + 7.9 * defaults.background.noise);
}

TEST(DisplayDefaults, DenseObjectsKeepTheDarkerMaterialAsBackground) {
  // A CT-like box: 60% of it a bright block (1000 ± 20), the rest air (0 ± 5).
  Volume volume = test::makeVolume({40, 40, 40}, [](int64_t x, int64_t y, int64_t z) {
    double noise = std::sin(double(x * 7 + y * 13 + z * 29)) * 5;
    return x < 24 ? 1000 + 4 * noise : noise;
  });
  DisplayDefaults defaults = displayDefaults(volume.channel(0), RangeRule::Auto);
  EXPECT_LT(defaults.range[0], 50);
  EXPECT_GT(defaults.range[1], 900);
  EXPECT_LT(defaults.opacityStart, 500);
}

}  // namespace
}  // namespace fathom
