// Measures how far each boundary method puts its peaks from the true iso-values on synthetic
// volumes (the numbers behind docs/analysis.md's comparison). Run with --gtest_filter=*Comparison*
// to see the table; the assertions pin the finding: sub-voxel refinement is within tolerance on
// every case and never worse than plain thresholding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "SyntheticVolumes.h"
#include "fathom/analysis/BoundaryIsovalues.h"

namespace fathom {
namespace {

struct Case {
  const char* name;
  Volume volume;
  std::vector<std::array<double, 2>> boundaries;  // {iso-value, contrast}
};

// Error of the nearest of the top-N peaks, in units of the boundary's contrast; 1 if absent.
double relativeError(const ScaleIsovalues& result, double isovalue, double contrast, size_t top) {
  double best = 1;
  for (size_t rank = 0; rank < std::min(top, result.peaks.size()); ++rank)
    best = std::min(best, std::abs(result.peaks[rank].value - isovalue) / contrast);
  return best;
}

TEST(BoundaryMethodComparison, SubvoxelIsAccurateAndPlainIsBiasedTowardsPlateaus) {
  std::vector<Case> cases;
  cases.push_back({"balls 10|100|200, blur 1.5, noise 5",
                   test::makeBalls({64, 64, 64}, 10, {{31.3, 32.1, 30.7, 25.3, 90}, {33.6, 30.2, 32.4, 11.7, 100}}, 1.5, 5),
                   {{55, 90}, {150, 100}}});
  cases.push_back({"balls, blur 1.5, noise 15",
                   test::makeBalls({64, 64, 64}, 10, {{31.3, 32.1, 30.7, 25.3, 90}, {33.6, 30.2, 32.4, 11.7, 100}}, 1.5, 15),
                   {{55, 90}, {150, 100}}});
  cases.push_back({"boxes 20|120|60, blur 1.2, noise 4 (edges between voxels)",
                   test::makeNestedBoxes(48, {20, 120, 60}, 9, 1.2, 4), {{70, 100}, {90, 60}}});
  cases.push_back({"boxes, blur 0.6, noise 2 (sharp)", test::makeNestedBoxes(48, {20, 120, 60}, 9, 0.6, 2),
                   {{70, 100}, {90, 60}}});
  const BoundaryMethod methods[] = {BoundaryMethod::Plain, BoundaryMethod::Suppressed, BoundaryMethod::Subvoxel};
  std::printf("%-58s %-10s %s\n", "volume", "method", "error / contrast per boundary (top-2 peaks)");
  for (const Case& testCase : cases) {
    double worst[3] = {0, 0, 0}, total[3] = {0, 0, 0};
    for (int method = 0; method < 3; ++method) {
      IsovalueOptions options;
      options.method = methods[method];
      ScaleIsovalues result = findIsovalues(testCase.volume, 0, options);
      std::printf("%-58s %-10s", testCase.name, std::string(toString(methods[method])).c_str());
      for (const auto& boundary : testCase.boundaries) {
        double error = relativeError(result, boundary[0], boundary[1], testCase.boundaries.size());
        worst[method] = std::max(worst[method], error);
        total[method] += error;
        std::printf(" %5.3f", error);
      }
      std::printf("\n");
    }
    EXPECT_LE(worst[2], 0.1) << testCase.name;
    EXPECT_LE(total[2], total[0] + 1e-9) << testCase.name;
  }
}

}  // namespace
}  // namespace fathom
