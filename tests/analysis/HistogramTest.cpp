#include "fathom/analysis/Histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "fathom/analysis/Smoothing.h"
#include "fathom/core/Error.h"

namespace fathom {
namespace {

TEST(Histogram, CountsTinyInputByHand) {
  std::vector<float> values{0, 1, 2, 3, 4};
  Histogram histogram = computeHistogram(values, {.bins = 5});
  // Range [0, 4], width 0.8: 0 -> bin 0, 1 -> 1 (1.25), 2 -> 2 (2.5), 3 -> 3 (3.75), 4 = high -> last bin.
  EXPECT_EQ(histogram.counts, (std::vector<double>{1, 1, 1, 1, 1}));
  Histogram two = computeHistogram(values, {.bins = 2});
  // [0, 2) holds 0 and 1; [2, 4] holds 2, 3 and 4.
  EXPECT_EQ(two.counts, (std::vector<double>{2, 3}));
  EXPECT_DOUBLE_EQ(two.binWidth(), 2.0);
  EXPECT_DOUBLE_EQ(two.binCenter(1), 3.0);
}

TEST(Histogram, MaskAndNonFiniteValuesAreLeftOut) {
  std::vector<float> values{0, 1, std::numeric_limits<float>::quiet_NaN(), 3, 10, std::numeric_limits<float>::infinity()};
  std::vector<uint8_t> mask{1, 1, 1, 1, 0, 1};
  Histogram histogram = computeHistogram(values, {.bins = 3}, mask);
  // Selected finite values: 0, 1, 3 -> range [0, 3], width 1: bins {0}, {1}, {3}.
  EXPECT_DOUBLE_EQ(histogram.low, 0);
  EXPECT_DOUBLE_EQ(histogram.high, 3);
  EXPECT_EQ(histogram.counts, (std::vector<double>{1, 1, 1}));
  EXPECT_THROW(computeHistogram(values, {.bins = 3}, std::vector<uint8_t>{1, 0}), ParameterError);
  EXPECT_THROW(computeHistogram(values, {.bins = 0}), ParameterError);
}

TEST(Histogram, ExplicitRangeCountsValuesOutside) {
  std::vector<float> values{-1, 0, 0.5, 1, 2};
  Histogram histogram = computeHistogram(values, {.bins = 2, .low = 0.0, .high = 1.0});
  EXPECT_EQ(histogram.counts, (std::vector<double>{1, 2}));
  EXPECT_EQ(histogram.outside, 2);
}

TEST(Histogram, WholeNumberDataGetsEqualValuesPerBin) {
  std::vector<float> values;
  for (int value = 0; value <= 9; ++value) values.push_back(float(value));
  ASSERT_TRUE(holdsWholeNumbers(values));
  Histogram histogram = computeHistogram(values, {.bins = 4, .integerValues = true});
  // Ten values, four bins: width ceil(10/4) = 3 from -0.5: {0,1,2} {3,4,5} {6,7,8} {9}.
  EXPECT_DOUBLE_EQ(histogram.low, -0.5);
  EXPECT_DOUBLE_EQ(histogram.binWidth(), 3.0);
  EXPECT_EQ(histogram.counts, (std::vector<double>{3, 3, 3, 1}));
  // Fewer values than bins: one bin per value.
  Histogram fine = computeHistogram(values, {.bins = 256, .integerValues = true});
  EXPECT_EQ(fine.binCount(), 10);
  EXPECT_DOUBLE_EQ(fine.binWidth(), 1.0);
  EXPECT_FALSE(holdsWholeNumbers(std::vector<float>{0.5f}));
}

TEST(Histogram, ConstantInputGetsAUnitRange) {
  std::vector<float> values(5, 7.0f);
  Histogram histogram = computeHistogram(values, {.bins = 4});
  EXPECT_DOUBLE_EQ(histogram.low, 6.5);
  EXPECT_DOUBLE_EQ(histogram.high, 7.5);
  EXPECT_DOUBLE_EQ(histogram.total(), 5);
}

TEST(Histogram, LogScaleIsLog10OfOnePlusCount) {
  Histogram histogram;
  histogram.counts = {0, 9, 99};
  Histogram scaled = logScaled(histogram);
  EXPECT_DOUBLE_EQ(scaled.counts[0], 0);
  EXPECT_DOUBLE_EQ(scaled.counts[1], 1);
  EXPECT_DOUBLE_EQ(scaled.counts[2], 2);
}

TEST(Smoothing, ConstantStaysConstantAndSpikeBecomesGaussian) {
  std::vector<double> constant(20, 3.0);
  for (double value : smoothGaussian(constant, 2.0)) EXPECT_NEAR(value, 3.0, 1e-12);
  std::vector<double> spike(41, 0.0);
  spike[20] = 1.0;
  std::vector<double> result = smoothGaussian(spike, 1.5);
  // Far from the ends the kernel is whole: weights exp(-k²/2σ²) / Σ.
  double sum = 0;
  for (int k = -6; k <= 6; ++k) sum += std::exp(-0.5 * k * k / 2.25);
  for (int k = -6; k <= 6; ++k) EXPECT_NEAR(result[size_t(20 + k)], std::exp(-0.5 * k * k / 2.25) / sum, 1e-12);
  EXPECT_EQ(result[13], 0.0);  // beyond 4 sigma (ceil(6) = 6 bins)
  EXPECT_EQ(smoothGaussian(spike, 0.0), spike);
  EXPECT_THROW(smoothGaussian(spike, -1.0), ParameterError);
}

}  // namespace
}  // namespace fathom
