#include "fathom/analysis/PeakFinding.h"

#include <gtest/gtest.h>

#include <vector>

#include "fathom/analysis/GradientThreshold.h"

namespace fathom {
namespace {

// Reference numbers from scipy 1.10: find_peaks, peak_prominences and
// peak_widths(rel_height=0.5) on the signal padded with one 0 on each side (positions shifted
// back by one).
TEST(PeakFinding, ProminenceAndHalfWidthsMatchScipyOnAHandMadeSignal) {
  std::vector<double> signal{0, 1, 3, 1, 2, 5, 2, 0};
  std::vector<Peak> peaks = findPeaks(signal);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_EQ(peaks[0].index, 5);  // most prominent first
  EXPECT_DOUBLE_EQ(peaks[0].prominence, 5);
  EXPECT_NEAR(peaks[0].leftPosition, 4.1666667, 1e-6);
  EXPECT_NEAR(peaks[0].rightPosition, 5.8333333, 1e-6);
  EXPECT_EQ(peaks[1].index, 2);
  // The 3 is separated from the higher 5 by the dip to 1: prominence 3 - max(0, 1) = 2.
  EXPECT_DOUBLE_EQ(peaks[1].prominence, 2);
  EXPECT_DOUBLE_EQ(peaks[1].leftPosition, 1.5);
  EXPECT_DOUBLE_EQ(peaks[1].rightPosition, 2.5);
}

TEST(PeakFinding, EdgesAndFlatTopsCount) {
  std::vector<double> signal{4, 4, 2, 3, 3, 3, 1, 6, 0.5, 0.5, 2};
  std::vector<Peak> peaks = findPeaks(signal);
  ASSERT_EQ(peaks.size(), 4u);
  // scipy: peaks 0, 4, 7, 10 with prominences 3, 1, 6, 1.5.
  EXPECT_EQ(peaks[0].index, 7);
  EXPECT_DOUBLE_EQ(peaks[0].prominence, 6);
  EXPECT_NEAR(peaks[0].leftPosition, 6.4, 1e-12);
  EXPECT_NEAR(peaks[0].rightPosition, 7.5454545, 1e-6);
  EXPECT_EQ(peaks[1].index, 0);  // the flat top {0, 1} at the left end
  EXPECT_DOUBLE_EQ(peaks[1].prominence, 3);
  EXPECT_DOUBLE_EQ(peaks[1].leftPosition, 0);  // -0.375 clamped to the first sample
  EXPECT_DOUBLE_EQ(peaks[1].rightPosition, 1.75);
  EXPECT_EQ(peaks[2].index, 10);  // the right end
  EXPECT_DOUBLE_EQ(peaks[2].prominence, 1.5);
  EXPECT_EQ(peaks[3].index, 4);  // middle of the flat top {3, 4, 5}
  EXPECT_DOUBLE_EQ(peaks[3].prominence, 1);
  EXPECT_DOUBLE_EQ(peaks[3].leftPosition, 2.5);
  EXPECT_DOUBLE_EQ(peaks[3].rightPosition, 5.25);
}

TEST(PeakFinding, MinimumProminenceDropsRipples) {
  std::vector<double> signal{0, 10, 0, 0.5, 0.4, 0.6, 0};
  EXPECT_EQ(findPeaks(signal).size(), 3u);
  std::vector<Peak> peaks = findPeaks(signal, 0.1);  // cutoff 1.0: drops the 0.6 (prominence 0.6) and the 0.5 (0.1)
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_EQ(peaks[0].index, 1);
  EXPECT_TRUE(findPeaks(std::vector<double>{}).empty());
  EXPECT_TRUE(findPeaks(std::vector<double>{2, 2, 2}).size() == 1);
}

TEST(GradientThreshold, OtsuSplitsTwoClustersBetweenThem) {
  Histogram histogram;
  histogram.low = 0;
  histogram.high = 10;
  histogram.counts = {0, 50, 80, 50, 0, 0, 0, 5, 8, 5};
  double threshold = otsuThreshold(histogram);
  EXPECT_GE(threshold, 4.0);
  EXPECT_LE(threshold, 7.0);
}

TEST(GradientThreshold, LogOtsuSeparatesNoiseFromEdgesWhateverTheirShare) {
  // Noise magnitudes around 1 and edge magnitudes around 30: the split must fall between them
  // both when edges are 2% and when they are 40% of the samples.
  for (double share : {0.02, 0.4}) {
    std::vector<float> magnitudes;
    for (int index = 0; index < 5000; ++index) {
      bool edge = index < int(share * 5000);
      double spread = 0.5 + double(index % 97) / 97.0;  // 0.5 .. 1.5
      magnitudes.push_back(float(edge ? 30 * spread : spread));
    }
    double threshold = logOtsuThreshold(magnitudes);
    EXPECT_GT(threshold, 1.5) << "share " << share;
    EXPECT_LT(threshold, 15.0) << "share " << share;
  }
  EXPECT_EQ(logOtsuThreshold(std::vector<float>(10, 0.0f)), 0.0);
}

TEST(GradientThreshold, QuantileInterpolatesLikeNumpy) {
  std::vector<float> values{4, 1, 3, 2, 5};
  EXPECT_DOUBLE_EQ(quantileOf(values, 0.5), 3);
  EXPECT_DOUBLE_EQ(quantileOf(values, 0.9), 4.6);  // numpy.quantile([1..5], 0.9) = 4.6
  EXPECT_DOUBLE_EQ(quantileOf(values, 0.0), 1);
  EXPECT_DOUBLE_EQ(quantileOf(values, 1.0), 5);
}

}  // namespace
}  // namespace fathom
