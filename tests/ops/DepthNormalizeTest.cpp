// depth_normalize against hand-computed results: a stack whose slices are the same pattern
// bleached with depth (v = a(z) u + b(z)) has slice percentiles a(z) q + b(z) exactly (u takes
// the values i / (n - 1), so numpy's linear percentile of u is q / 100), and every normalized
// slice must equal P_lo + (u - q_lo) (P_hi - P_lo) / (q_hi - q_lo), P the medians over z. Also:
// the smoothing averages neighboring slices' percentiles, a flat slice is only shifted, NaN stays
// NaN, and parameters are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "OpsTestSupport.h"
#include "fathom/core/Error.h"
#include "fathom/ops/DepthNormalize.h"

namespace fathom {
namespace {

constexpr Index3 kDims{10, 10, 7};  // 100 voxels per slice: u = i / 99

double bleach(int64_t z) { return 100.0 * std::pow(0.8, double(z)); }
double background(int64_t z) { return 10.0 + 2.0 * double(z); }
double pattern(int64_t x, int64_t y) { return double((x * 37 + y * 11) % 100) / 99.0; }  // a permutation of i / 99

Volume bleachedStack() {
  return test::makeVolume(kDims, [](int64_t x, int64_t y, int64_t z) { return bleach(z) * pattern(x, y) + background(z); });
}

double medianOf(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.size() % 2 ? values[values.size() / 2] : 0.5 * (values[values.size() / 2 - 1] + values[values.size() / 2]);
}

TEST(DepthNormalize, BleachedSlicesBecomeTheSame) {
  Volume volume = bleachedStack();
  auto op = test::makeOp("depth_normalize", {{"low", 5.0}, {"high", 95.0}, {"smoothing", 1.0}}, volume);
  std::vector<float> result = test::computeWhole(*op, volume);
  std::vector<double> lows, highs;
  for (int64_t z = 0; z < kDims.z; ++z) lows.push_back(bleach(z) * 0.05 + background(z)), highs.push_back(bleach(z) * 0.95 + background(z));
  const double referenceLow = medianOf(lows), referenceHigh = medianOf(highs);
  for (int64_t z = 0; z < kDims.z; ++z)
    for (int64_t y = 0; y < kDims.y; ++y)
      for (int64_t x = 0; x < kDims.x; ++x) {
        double expected = referenceLow + (pattern(x, y) - 0.05) * (referenceHigh - referenceLow) / 0.9;
        ASSERT_NEAR(result[size_t(volume.grid().index(x, y, z))], expected, 1e-4) << x << "," << y << "," << z;
      }
}

TEST(DepthNormalize, SmoothingAveragesNeighboringSlices) {
  Volume volume = bleachedStack();
  auto op = test::makeOp("depth_normalize", {{"low", 0.0}, {"high", 100.0}, {"smoothing", 3.0}}, volume);
  op->prepare(std::as_const(volume).block(0));
  auto& normalize = dynamic_cast<const DepthNormalize&>(*op);
  // Percentiles 0 and 100 are each slice's min and max; slice 3 averages slices 2..4, slice 0
  // (at the edge) slices 0..1.
  auto minimum = [](int64_t z) { return background(z); };
  auto maximum = [](int64_t z) { return bleach(z) + background(z); };
  std::vector<double> lows, highs;
  for (int64_t z = 0; z < kDims.z; ++z) {
    int64_t from = std::max<int64_t>(0, z - 1), to = std::min<int64_t>(kDims.z - 1, z + 1);
    double low = 0, high = 0;
    for (int64_t other = from; other <= to; ++other) low += minimum(other), high += maximum(other);
    lows.push_back(low / double(to - from + 1)), highs.push_back(high / double(to - from + 1));
  }
  const double referenceLow = medianOf(lows), referenceHigh = medianOf(highs);
  for (int64_t z : {0, 3, 6}) {
    double scale = (referenceHigh - referenceLow) / (highs[size_t(z)] - lows[size_t(z)]);
    EXPECT_NEAR(normalize.scale(z), scale, 1e-6) << z;  // the volume holds float32 values
    EXPECT_NEAR(normalize.offset(z), referenceLow - lows[size_t(z)] * scale, 1e-4) << z;
  }
}

TEST(DepthNormalize, FlatSlicesShiftAndNaNStaysNaN) {
  Volume volume = test::makeVolume({4, 4, 3}, [](int64_t x, int64_t, int64_t z) {
    if (z == 1) return 7.0;  // no spread
    return double(x) + 10.0 * double(z);
  });
  volume.at(0, 0, 2) = std::nanf("");
  auto op = test::makeOp("depth_normalize", {{"smoothing", 1.0}}, volume);
  std::vector<float> result = test::computeWhole(*op, volume);
  auto& normalize = dynamic_cast<const DepthNormalize&>(*op);
  EXPECT_EQ(normalize.scale(1), 1.0);
  EXPECT_TRUE(std::isnan(result[size_t(volume.grid().index(0, 0, 2))]));
  EXPECT_TRUE(std::isfinite(result[size_t(volume.grid().index(1, 0, 2))]));
}

TEST(DepthNormalize, RejectsLowAboveHigh) {
  Volume volume = bleachedStack();
  EXPECT_THROW(test::makeOp("depth_normalize", {{"low", 50.0}, {"high", 50.0}}, volume), ParameterError);
  EXPECT_THROW(test::makeOp("depth_normalize", {{"smoothing", 4.0}}, volume), ParameterError);
}

}  // namespace
}  // namespace fathom
