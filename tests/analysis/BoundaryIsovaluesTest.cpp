#include "fathom/analysis/BoundaryIsovalues.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "SyntheticVolumes.h"
#include "fathom/core/Error.h"

namespace fathom {
namespace {

using test::Ball;

struct Boundary {
  double inside, outside;
  double isovalue() const { return 0.5 * (inside + outside); }
  double contrast() const { return std::abs(inside - outside); }
};

// Index of the first of the top `top` peaks within 10% of the boundary's contrast, or -1.
int matchingPeak(const ScaleIsovalues& result, const Boundary& boundary, int top) {
  for (int rank = 0; rank < std::min<int>(top, int(result.peaks.size())); ++rank)
    if (std::abs(result.peaks[size_t(rank)].value - boundary.isovalue()) <= 0.1 * boundary.contrast()) return rank;
  return -1;
}

std::string describe(const ScaleIsovalues& result) {
  std::string text = "threshold " + std::to_string(result.threshold) + " (" + result.thresholdRule + "), " +
                     std::to_string(result.boundaryVoxels) + " voxels; peaks:";
  for (const Isovalue& peak : result.peaks)
    text += " " + std::to_string(peak.value) + " [" + std::to_string(peak.low) + ", " + std::to_string(peak.high) +
            "] p=" + std::to_string(peak.prominence);
  return text;
}

// Every true boundary is matched by one of the top (number of boundaries) peaks, so plateau
// intensities cannot rank above any of them.
void expectBoundariesFound(const Volume& volume, const std::vector<Boundary>& boundaries, const IsovalueOptions& options,
                           const std::string& label) {
  ScaleIsovalues result = findIsovalues(volume, 0, options);
  for (const Boundary& boundary : boundaries)
    EXPECT_GE(matchingPeak(result, boundary, int(boundaries.size())), 0)
        << label << ": boundary " << boundary.outside << "|" << boundary.inside << " (iso " << boundary.isovalue()
        << ") not among the top " << boundaries.size() << " peaks; " << describe(result);
}

// Nested balls 10 | 100 | 200 blurred by sigma 1.5, noise 5: boundaries at 55 and 150.
Volume nestedBalls(double noise) {
  return test::makeBalls({64, 64, 64}, 10, {{31.3, 32.1, 30.7, 25.3, 90}, {33.6, 30.2, 32.4, 11.7, 100}}, 1.5, noise);
}

TEST(BoundaryIsovalues, NestedBallsDefaultThreshold) {
  for (double noise : {0.0, 5.0, 15.0})
    expectBoundariesFound(nestedBalls(noise), {{100, 10}, {200, 100}}, {}, "balls, noise " + std::to_string(noise));
}

TEST(BoundaryIsovalues, NestedBallsExplicitQuantile) {
  for (double quantile : {0.8, 0.9, 0.97})
    expectBoundariesFound(nestedBalls(5), {{100, 10}, {200, 100}}, {.gradientQuantile = quantile},
                          "balls, quantile " + std::to_string(quantile));
}

TEST(BoundaryIsovalues, NestedBoxesWithEdgesBetweenVoxels) {
  // 20 | 120 | 60: a bright shell around a darker core; boundaries at 70 and 90 (contrasts 100, 60).
  Volume boxes = test::makeNestedBoxes(48, {20, 120, 60}, 9, 1.2, 4);
  expectBoundariesFound(boxes, {{120, 20}, {60, 120}}, {}, "boxes, default");
  expectBoundariesFound(boxes, {{120, 20}, {60, 120}}, {.gradientQuantile = 0.8}, "boxes, quantile 0.8");
}

TEST(BoundaryIsovalues, SmallAndLargeBoundaryFractions) {
  // One small ball in a big noisy volume: its boundary is well under 2% of the voxels.
  Volume sparse = test::makeBalls({80, 80, 80}, 50, {{40.2, 39.6, 40.5, 7.3, 150}}, 1.0, 6);
  expectBoundariesFound(sparse, {{200, 50}}, {}, "sparse");
  // Many balls packed close: boundaries are a large share of the volume.
  std::vector<Ball> balls;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) balls.push_back({8.3 + 16 * i, 7.9 + 16 * j, 8.1 + 16 * k, 5.2, 80});
  Volume dense = test::makeBalls({48, 48, 48}, 0, balls, 1.0, 4);
  expectBoundariesFound(dense, {{80, 0}}, {}, "dense");
}

TEST(BoundaryIsovalues, PeaksReportIntervalsAndCounts) {
  ScaleIsovalues result = findIsovalues(nestedBalls(5), 0, {});
  ASSERT_GE(result.peaks.size(), 2u);
  for (const Isovalue& peak : result.peaks) {
    EXPECT_LE(peak.low, peak.value);
    EXPECT_GE(peak.high, peak.value);
    EXPECT_GT(peak.count, 0);
    EXPECT_LE(peak.count, result.boundaryVoxels);
  }
  for (size_t rank = 1; rank < result.peaks.size(); ++rank)
    EXPECT_GE(result.peaks[rank - 1].prominence, result.peaks[rank].prominence);
  EXPECT_GT(result.threshold, 0);
}

TEST(BoundaryIsovalues, RegionRestrictsTheVoxels) {
  Volume balls = nestedBalls(5);
  IsovalueOptions options;
  // A slab through the top of the outer ball only (the inner one spans z 20.7..44.1).
  options.region = Box{{0, 0, 4}, {64, 64, 12}};
  ScaleIsovalues result = findIsovalues(balls, 0, options);
  EXPECT_GE(matchingPeak(result, {100, 10}, 1), 0) << describe(result);
  EXPECT_EQ(matchingPeak(result, {200, 100}, 3), -1) << describe(result);
}

TEST(BoundaryIsovalues, RejectsInconsistentOptions) {
  Volume balls = nestedBalls(0);
  EXPECT_THROW(findIsovalues(balls, 0, {.gradientThreshold = 1.0, .gradientQuantile = 0.5}), ParameterError);
  EXPECT_THROW(findIsovalues(balls, 0, {.gradientQuantile = 1.5}), ParameterError);
  EXPECT_THROW(findIsovalues(balls, 1, {}), ParameterError);
  EXPECT_THROW(findIsovalues(balls, 0, {.sigma = -1}), ParameterError);
}

}  // namespace
}  // namespace fathom
