// Statistics against references computed here: moments by hand, quantiles by sorting, the median
// deviation by the grouped-data formula.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "fathom/volume/Statistics.h"

namespace fathom {
namespace {

TEST(Statistics, HandComputedMomentsAndQuantiles) {
  // Values 1..5: mean 3, population variance 2, median 3.
  std::vector<float> values{5, 1, 4, 2, 3};
  Statistics stats = computeStatistics(values, {0.0, 0.5, 1.0});
  EXPECT_DOUBLE_EQ(stats.min, 1);
  EXPECT_DOUBLE_EQ(stats.max, 5);
  EXPECT_NEAR(stats.mean, 3, 1e-12);
  EXPECT_NEAR(stats.std, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(stats.quantiles[0], 1, 1e-3);
  EXPECT_NEAR(stats.quantiles[1], 3, 1e-3);
  EXPECT_NEAR(stats.quantiles[2], 5, 1e-3);
}

TEST(Statistics, IgnoresNonFiniteValues) {
  std::vector<float> values{1, std::numeric_limits<float>::quiet_NaN(), 3};
  Statistics stats = computeStatistics(values, {});
  EXPECT_EQ(stats.nonFiniteCount, 1);
  EXPECT_DOUBLE_EQ(stats.mean, 2);
}

// Whole numbers get one bin per value: every quantile is the exact value of its rank (numpy's
// method='lower'), found here by sorting.
TEST(Statistics, QuantilesOfWholeNumbersAreExact) {
  std::mt19937 random(7);
  std::poisson_distribution<int> counts(300);
  std::vector<float> values(200001);
  for (float& value : values) value = float(counts(random) - 150);
  values[17] = 2700;  // a wide range: a 65536-bin histogram over min..max would not hit integers
  const std::vector<double> levels{0.001, 0.01, 0.25, 0.5, 0.9, 0.999, 1.0};
  Statistics stats = computeStatistics(values, levels);
  ASSERT_TRUE(stats.wholeNumbers);
  std::vector<float> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  for (size_t index = 0; index < levels.size(); ++index)
    EXPECT_EQ(stats.quantiles[index], sorted[size_t(levels[index] * double(sorted.size() - 1))]) << levels[index];
}

TEST(Statistics, QuantilesOfOtherValuesAreWithinABin) {
  std::mt19937 random(8);
  std::normal_distribution<float> normal(0, 1);
  std::vector<float> values(100000);
  for (float& value : values) value = normal(random);
  Statistics stats = computeStatistics(values, {0.05, 0.5, 0.95});
  EXPECT_FALSE(stats.wholeNumbers);
  std::vector<float> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double bin = (stats.max - stats.min) / 65535;
  EXPECT_NEAR(stats.quantiles[0], sorted[size_t(0.05 * 99999)], bin);
  EXPECT_NEAR(stats.quantiles[1], sorted[size_t(0.5 * 99999)], bin);
  EXPECT_NEAR(stats.quantiles[2], sorted[size_t(0.95 * 99999)], bin);
}

// Deviations from 10 of {10, 10, 11, 9, 13}: 0, 0, 1, 1, 3. As grouped data (d >= 1 standing
// for [d - 1/2, d + 1/2]), the middle of 5 (2.5) lies a quarter into the group of 1 (2 values
// before it, 2 in it): 0.5 + (2.5 - 2) / 2 = 0.75.
TEST(Statistics, MedianDeviationOfWholeNumbersByHand) {
  std::vector<float> values{10, 10, 11, 9, 13};
  Statistics stats = computeStatistics(values, {});
  EXPECT_DOUBLE_EQ(*medianDeviation(stats, 10, 1e9), 0.75);
  // Without the values at 10: 1, 1, 3, the middle (1.5) three quarters into the group of 1.
  EXPECT_DOUBLE_EQ(*medianDeviation(stats, 10, 1e9, 10.0), 1.25);
  // Only values up to 11: 0, 0, 1, 1, the middle (2) at the start of the group of 1.
  EXPECT_DOUBLE_EQ(*medianDeviation(stats, 10, 11), 0.5);
  // More than half the values at the center (a background clipped at one value): 0, exactly.
  std::vector<float> clipped{0, 0, 0, 0, 0, 1, 2, 5};
  EXPECT_DOUBLE_EQ(*medianDeviation(computeStatistics(clipped, {}), 0, 1e9), 0.0);
  // A center between bins, or values that are not whole numbers, are not read off the histogram.
  EXPECT_FALSE(medianDeviation(stats, 10.5, 1e9));
  std::vector<float> fractions{0.5f, 1.5f, 2.25f};
  EXPECT_FALSE(medianDeviation(computeStatistics(fractions, {}), 1, 1e9));
}

}  // namespace
}  // namespace fathom
