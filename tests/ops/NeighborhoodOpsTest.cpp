#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

#include "OpsTestSupport.h"

namespace fathom {
using namespace fathom::test;

namespace {
bool inInterior(const Volume& volume, Index3 p, Index3 margin) {
  Index3 d = volume.dims();
  return p.x >= margin.x && p.y >= margin.y && p.z >= margin.z && p.x < d.x - margin.x && p.y < d.y - margin.y &&
         p.z < d.z - margin.z;
}
template <class F>
void forEachVoxel(const Volume& volume, F&& f) {
  Index3 d = volume.dims();
  for (int64_t z = 0; z < d.z; ++z)
    for (int64_t y = 0; y < d.y; ++y)
      for (int64_t x = 0; x < d.x; ++x) f(x, y, z);
}
}  // namespace

TEST(GaussianOp, LinearRampIsUnchangedAwayFromTheBorder) {
  Volume volume = makeVolume({30, 28, 26}, [](int64_t x, int64_t y, int64_t z) { return 2.0 * x - 1.5 * y + 0.5 * z + 10; });
  auto op = makeOp("gaussian", {{"sigma", 1.5}}, volume);
  EXPECT_EQ(op->radius(), (Index3{6, 6, 6}));  // ceil(4 * 1.5)
  auto result = computeWhole(*op, volume);
  int checked = 0;
  forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
    if (!inInterior(volume, {x, y, z}, op->radius())) return;
    ++checked;
    EXPECT_NEAR(valueAt(result, volume, x, y, z), volume.at(x, y, z), 2e-4);
  });
  EXPECT_GT(checked, 1000);
}

TEST(GaussianOp, KeepsTheSumOfAnImpulseAndMatchesTheSampledKernel) {
  Volume volume = makeVolume({21, 21, 21}, [](int64_t x, int64_t y, int64_t z) { return x == 10 && y == 10 && z == 10 ? 1000.0 : 0.0; });
  auto op = makeOp("gaussian", {{"sigma_x", 1.0}, {"sigma_y", 2.0}, {"sigma_z", 0.75}}, volume);
  EXPECT_EQ(op->radius(), (Index3{4, 8, 3}));
  auto result = computeWhole(*op, volume);
  double sum = std::accumulate(result.begin(), result.end(), 0.0);
  EXPECT_NEAR(sum, 1000.0, 1e-3);
  // The impulse response is the product of the three normalized 1D kernels.
  auto kernel = [](double sigma, int64_t d) {
    int64_t reach = int64_t(std::ceil(4 * sigma));
    if (std::abs(d) > reach) return 0.0;
    double total = 0;
    for (int64_t k = -reach; k <= reach; ++k) total += std::exp(-0.5 * double(k * k) / (sigma * sigma));
    return std::exp(-0.5 * double(d * d) / (sigma * sigma)) / total;
  };
  forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
    double expected = 1000.0 * kernel(1.0, x - 10) * kernel(2.0, y - 10) * kernel(0.75, z - 10);
    EXPECT_NEAR(valueAt(result, volume, x, y, z), expected, 1e-4);
  });
}

TEST(GaussianOp, PhysicalSigmaIsDividedBySpacing) {
  Volume volume = makeVolume({8, 8, 8}, [](int64_t x, int64_t, int64_t) { return double(x); }, {0.5, 1.0, 2.0});
  auto op = makeOp("gaussian", {{"sigma", 1.0}, {"physical", true}}, volume);
  EXPECT_EQ(op->radius(), (Index3{8, 4, 2}));  // sigma 2, 1, 0.5 voxels
}

TEST(MeanOp, AveragesTheClampedCube) {
  // 3x1x1 volume [0, 3, 9], size 3: x only has real neighbors; y and z clamp to the voxel itself.
  Volume volume = makeVolume({3, 1, 1}, [](int64_t x, int64_t, int64_t) { return x == 0 ? 0.0 : x == 1 ? 3.0 : 9.0; });
  auto op = makeOp("mean", {{"size", 3.0}}, volume);
  auto result = computeWhole(*op, volume);
  EXPECT_FLOAT_EQ(result[0], 1.0f);   // (0 + 0 + 3) / 3
  EXPECT_FLOAT_EQ(result[1], 4.0f);   // (0 + 3 + 9) / 3
  EXPECT_FLOAT_EQ(result[2], 7.0f);   // (3 + 9 + 9) / 3
}

TEST(MeanOp, EqualsTheDirectAverageOnNoise) {
  Volume volume = makeNoiseVolume({12, 11, 10}, 5);
  auto op = makeOp("mean", {{"size", 5.0}}, volume);
  auto result = computeWhole(*op, volume);
  Index3 d = volume.dims();
  forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
    double sum = 0;
    for (int64_t dz = -2; dz <= 2; ++dz)
      for (int64_t dy = -2; dy <= 2; ++dy)
        for (int64_t dx = -2; dx <= 2; ++dx)
          sum += volume.at(std::clamp<int64_t>(x + dx, 0, d.x - 1), std::clamp<int64_t>(y + dy, 0, d.y - 1),
                           std::clamp<int64_t>(z + dz, 0, d.z - 1));
    EXPECT_NEAR(valueAt(result, volume, x, y, z), sum / 125, 1e-6);
  });
}

namespace {
// scipy's uniform_filter with size 3: three 1D passes z, y, x, each summing in double and
// rounding to float32, computed here the plain way.
std::vector<float> threeRoundedPasses(const Volume& volume) {
  const Index3 d = volume.dims();
  std::vector<float> current(volume.channel(0).begin(), volume.channel(0).end());
  for (int axis : {2, 1, 0}) {
    std::vector<float> next(current.size());
    forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
      auto at = [&](int64_t offset) {
        Index3 p{x, y, z};
        p[axis] = std::clamp<int64_t>(p[axis] + offset, 0, d[axis] - 1);
        return double(current[size_t(volume.grid().index(p.x, p.y, p.z))]);
      };
      next[size_t(volume.grid().index(x, y, z))] = float((at(-1) + at(0) + at(1)) * (1.0 / 3.0));
    });
    current = std::move(next);
  }
  return current;
}

// Voxels whose bits differ (NaN equals NaN).
int64_t differentBits(const std::vector<float>& result, const std::vector<float>& expected) {
  int64_t count = 0;
  for (size_t index = 0; index < expected.size(); ++index) {
    const bool bothNaN = std::isnan(result[index]) && std::isnan(expected[index]);
    count += !bothNaN && std::memcmp(&result[index], &expected[index], sizeof(float)) != 0;
  }
  return count;
}
}  // namespace

// The mean is exactly those bits, for a row width that no vector length divides.
TEST(MeanOp, SizeThreeGivesTheBitsOfThreeRoundedPasses) {
  Volume volume = makeNoiseVolume({37, 13, 9}, 11);
  auto op = makeOp("mean", {{"size", 3.0}}, volume);
  EXPECT_EQ(differentBits(computeWhole(*op, volume), threeRoundedPasses(volume)), 0);
}

// Integers next to 2^24, where floats step by 2 above and by 1 below: many means fall exactly
// halfway between two floats, and every pass must round them to even as a conversion does.
TEST(MeanOp, SizeThreeRoundsTiesToEvenAsAConversionDoes) {
  Volume volume = makeVolume({29, 11, 10}, [](int64_t x, int64_t y, int64_t z) {
    const int64_t offset = (x * 5 + y * 3 + z * 7) % 11 - 7;  // -7 ... 3
    return std::ldexp(1.0, 24) + double(offset < 0 ? offset : 2 * offset);
  });
  const std::vector<float> expected = threeRoundedPasses(volume);
  auto op = makeOp("mean", {{"size", 3.0}}, volume);
  EXPECT_EQ(differentBits(computeWhole(*op, volume), expected), 0);
}

// Mean 3 rounds inside double where that equals a conversion to float; float subnormals,
// infinities and NaN are where it does not, and must still give the plain passes' bits, as must
// zeros of either sign. Each
// kind fills only some slices, so that some parallel tasks meet it and others do not.
TEST(MeanOp, SizeThreeGivesThoseBitsForSubnormalsInfinitiesAndNaN) {
  const double subnormal = std::numeric_limits<float>::denorm_min();
  const double smallestNormal = std::numeric_limits<float>::min();
  const std::vector<std::pair<std::string, std::function<double(int64_t)>>> kinds{
      {"float subnormals", [&](int64_t cell) { return cell == 0 ? 3 * subnormal : cell == 1 ? -smallestNormal : cell == 2 ? 1.5 * smallestNormal : 0.0; }},
      {"normal floats with subnormal means",
       [&](int64_t cell) { return cell == 0 ? smallestNormal * (1 + 0x1p-23) : cell == 1 ? -smallestNormal : 0.0; }},
      {"infinities", [&](int64_t cell) { return cell == 0 ? INFINITY : cell == 1 ? -INFINITY : 10.0 * cell; }},
      {"NaN", [&](int64_t cell) { return cell == 0 ? NAN : 100.0 * cell; }},
      // Zero's sign survives a mean only where all 27 voxels are -0: +0 only where cell is 0.
      {"negative zeros", [&](int64_t cell) { return cell == 0 ? 0.0 : -0.0; }}};
  for (const auto& [kind, valueOf] : kinds) {
    Volume volume = makeVolume({41, 7, 24}, [&](int64_t x, int64_t y, int64_t z) -> double {
      const int64_t cell = (x * 7 + y * 3 + z) % 5;
      if (z < 6 || z >= 12) return 1000.0 + cell;
      // The infinities, NaN and +0 at a few voxels only: everywhere else the means stay finite,
      // or -0.
      if (kind == "infinities" || kind == "NaN" || kind == "negative zeros")
        return x % 13 == 2 ? valueOf(cell) : valueOf(4);
      return valueOf(cell);
    });
    auto op = makeOp("mean", {{"size", 3.0}}, volume);
    EXPECT_EQ(differentBits(computeWhole(*op, volume), threeRoundedPasses(volume)), 0) << kind;
  }
}

TEST(MedianOp, RemovesAnIsolatedSpikeAndKeepsAStep) {
  Volume volume = makeVolume({9, 9, 9}, [](int64_t x, int64_t y, int64_t z) {
    if (x == 4 && y == 4 && z == 4) return 1000.0;
    return x < 6 ? 1.0 : 5.0;
  });
  for (double size : {3.0, 5.0, 7.0}) {
    auto op = makeOp("median", {{"size", size}}, volume);
    auto result = computeWhole(*op, volume);
    EXPECT_EQ(valueAt(result, volume, 4, 4, 4), 1.0f) << size;
    // The step at x = 6 stays where it is (a majority of each window is on the voxel's side).
    for (int64_t x = 0; x < 9; ++x) EXPECT_EQ(valueAt(result, volume, x, 0, 0), x < 6 ? 1.0f : 5.0f) << size << " " << x;
  }
}

TEST(MedianOp, HandComputedWindow) {
  // 3x3x3 volume with values 0..26 in a scrambled order: the center's window is the whole volume,
  // whose median is 13.
  Volume volume = makeVolume({3, 3, 3}, [](int64_t x, int64_t y, int64_t z) { return double((x + 3 * y + 9 * z) * 10 % 27); });
  auto op = makeOp("median", {{"size", 3.0}}, volume);
  auto result = computeWhole(*op, volume);
  EXPECT_EQ(valueAt(result, volume, 1, 1, 1), 13.0f);
  // Corner (0,0,0): clamping repeats values; window = v(a,b,c) with a,b,c in {0,0,1} per axis.
  std::vector<float> window;
  for (int z : {0, 0, 1})
    for (int y : {0, 0, 1})
      for (int x : {0, 0, 1}) window.push_back(volume.at(x, y, z));
  std::nth_element(window.begin(), window.begin() + 13, window.end());
  EXPECT_EQ(valueAt(result, volume, 0, 0, 0), window[13]);
}

// The selection network against a plain sort, on noise with repeated values (ties) and widths
// that are not multiples of the 16 lanes.
TEST(MedianOp, NetworkEqualsSortingOnNoiseWithTies) {
  Volume volume = makeVolume({19, 9, 8}, [](int64_t x, int64_t y, int64_t z) { return double((x * 7 + y * 13 + z * 29) % 11); });
  Volume noise = makeNoiseVolume({35, 6, 7}, 9);
  for (const Volume* source : {&volume, &noise})
    for (int64_t size : {3, 5, 7}) {
      auto result = computeWhole(*makeOp("median", {{"size", double(size)}}, *source), *source);
      const int64_t half = size / 2;
      Index3 d = source->dims();
      forEachVoxel(*source, [&](int64_t x, int64_t y, int64_t z) {
        std::vector<float> window;
        for (int64_t dz = -half; dz <= half; ++dz)
          for (int64_t dy = -half; dy <= half; ++dy)
            for (int64_t dx = -half; dx <= half; ++dx)
              window.push_back(source->at(std::clamp<int64_t>(x + dx, 0, d.x - 1), std::clamp<int64_t>(y + dy, 0, d.y - 1),
                                          std::clamp<int64_t>(z + dz, 0, d.z - 1)));
        std::sort(window.begin(), window.end());
        ASSERT_EQ(valueAt(result, *source, x, y, z), window[window.size() / 2]) << size << " at " << x << "," << y << "," << z;
      });
    }
}

TEST(LaplacianSharpenOp, LaplacianOfAQuadraticIsConstant) {
  // f = x² + 2y² + 3z²: the 6-neighbor Laplacian is exactly 2 + 4 + 6 = 12 in the interior.
  Volume volume = makeVolume({10, 10, 10}, [](int64_t x, int64_t y, int64_t z) { return double(x * x + 2 * y * y + 3 * z * z); });
  auto op = makeOp("laplacian_sharpen", {{"strength", 0.25}}, volume);
  auto result = computeWhole(*op, volume);
  forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
    if (!inInterior(volume, {x, y, z}, {1, 1, 1})) return;
    EXPECT_FLOAT_EQ(valueAt(result, volume, x, y, z), volume.at(x, y, z) - 0.25f * 12);
  });
  // At the corner clamping gives one-sided differences: along x, f(1) - f(0) = 1 (twice 0 - 0 + 1).
  EXPECT_FLOAT_EQ(valueAt(result, volume, 0, 0, 0), 0 - 0.25f * (1 + 2 + 3));
}

TEST(UnsharpOp, CombinesTheVolumeWithItsMean) {
  Volume volume = makeNoiseVolume({9, 8, 7}, 11);
  auto unsharp = makeOp("unsharp", {{"k", 3.0}, {"size", 3.0}}, volume);
  auto mean = makeOp("mean", {{"size", 3.0}}, volume);
  auto sharpened = computeWhole(*unsharp, volume);
  auto averaged = computeWhole(*mean, volume);
  for (size_t index = 0; index < sharpened.size(); ++index)
    EXPECT_NEAR(sharpened[index], 3 * volume.channel(0)[index] - 2 * averaged[index], 1e-5);
  auto identity = makeOp("unsharp", {{"k", 1.0}}, volume);
  auto same = computeWhole(*identity, volume);
  for (size_t index = 0; index < same.size(); ++index) EXPECT_EQ(same[index], volume.channel(0)[index]);
}

TEST(GradientMagnitudeOp, SobelOfARampIsItsSlope) {
  Volume volume = makeVolume({12, 12, 12}, [](int64_t x, int64_t y, int64_t z) { return 3.0 * x + 4.0 * y - 12.0 * z; });
  auto op = makeOp("gradient_magnitude", {}, volume);
  auto result = computeWhole(*op, volume);
  forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
    if (!inInterior(volume, {x, y, z}, {1, 1, 1})) return;
    EXPECT_NEAR(valueAt(result, volume, x, y, z), 13.0, 1e-4);  // sqrt(9 + 16 + 144)
  });
  // On the x = 0 face the x difference is one-sided (half the central one): gx = 1.5.
  EXPECT_NEAR(valueAt(result, volume, 0, 5, 5), std::sqrt(1.5 * 1.5 + 16 + 144), 1e-4);
}

// The 27-point Sobel sums written out directly, in double, with clamp to edge: an independent
// reference for the separable passes, on shapes that end rows mid-chunk, have one row or one
// slice, or are a single voxel.
TEST(GradientMagnitudeOp, MatchesTheDirectSobelSumOnEveryShape) {
  for (Index3 dims : {Index3{1, 1, 1}, Index3{17, 1, 1}, Index3{1, 9, 1}, Index3{33, 2, 1}, Index3{16, 3, 2},
                      Index3{31, 7, 5}, Index3{48, 1, 4}, Index3{5, 6, 7}}) {
    Volume volume = makeNoiseVolume(dims, 77);
    auto op = makeOp("gradient_magnitude", {}, volume);
    const std::vector<float> result = computeWhole(*op, volume);
    const auto values = volume.channel(0);
    int64_t mismatches = 0;
    forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
      double g[3] = {0, 0, 0};
      for (int64_t dz = -1; dz <= 1; ++dz)
        for (int64_t dy = -1; dy <= 1; ++dy)
          for (int64_t dx = -1; dx <= 1; ++dx) {
            const int64_t px = std::clamp<int64_t>(x + dx, 0, dims.x - 1),
                          py = std::clamp<int64_t>(y + dy, 0, dims.y - 1),
                          pz = std::clamp<int64_t>(z + dz, 0, dims.z - 1);
            const double v = values[size_t(volume.grid().index(px, py, pz))];
            const int64_t d[3] = {dx, dy, dz};
            for (int axis = 0; axis < 3; ++axis) {
              double weight = double(d[axis]);  // [-1, 0, 1] along the axis
              for (int other = 0; other < 3; ++other)
                if (other != axis) weight *= 2 - std::abs(d[other]);  // [1, 2, 1] along the others
              g[axis] += weight * v;
            }
          }
      const double expected = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) / 32;
      mismatches += std::abs(valueAt(result, volume, x, y, z) - expected) > 1e-5 * (1 + expected);
    });
    EXPECT_EQ(mismatches, 0) << dims.x << "x" << dims.y << "x" << dims.z;
  }
}

TEST(DiffusionOp, LeavesAConstantFieldAlone) {
  Volume volume = makeVolume({10, 9, 8}, [](int64_t, int64_t, int64_t) { return 42.5; });
  auto op = makeOp("diffusion", {{"iterations", 4.0}, {"conductance", 3.0}}, volume);
  auto result = computeWhole(*op, volume);
  for (float value : result) EXPECT_EQ(value, 42.5f);
}

TEST(DiffusionOp, OneStepMatchesTheHandComputedFlux) {
  // A single bright voxel (10 on 0): one step moves dt * g(10) * 10 to each of its 6 neighbors.
  Volume volume = makeVolume({5, 5, 5}, [](int64_t x, int64_t y, int64_t z) { return x == 2 && y == 2 && z == 2 ? 10.0 : 0.0; });
  for (std::string function : {"exp", "quadratic"}) {
    auto op = makeOp("diffusion", {{"iterations", 1.0}, {"dt", 0.1}, {"conductance", 5.0}, {"function", function}}, volume);
    auto result = computeWhole(*op, volume);
    double g = function == "exp" ? std::exp(-4.0) : 1.0 / (1.0 + 4.0);  // (10/5)² = 4
    EXPECT_NEAR(valueAt(result, volume, 2, 2, 2), 10 - 0.1 * 6 * g * 10, 1e-5) << function;
    EXPECT_NEAR(valueAt(result, volume, 3, 2, 2), 0.1 * g * 10, 1e-6) << function;
    EXPECT_NEAR(valueAt(result, volume, 2, 2, 1), 0.1 * g * 10, 1e-6) << function;
    EXPECT_EQ(valueAt(result, volume, 3, 3, 2), 0.0f) << function;
    // The scheme conserves the total (zero flux through the clamped border).
    EXPECT_NEAR(std::accumulate(result.begin(), result.end(), 0.0), 10.0, 1e-5);
  }
}

TEST(MorphologyOps, DilateAndErodeAreDual) {
  Volume volume = makeNoiseVolume({11, 10, 9}, 21);
  Volume negated = makeVolume(volume.dims(), [&](int64_t x, int64_t y, int64_t z) { return -volume.at(x, y, z); });
  for (double size : {1.0, 3.0, 5.0}) {
    auto dilated = computeWhole(*makeOp("dilate", {{"size", size}}, volume), volume);
    auto eroded = computeWhole(*makeOp("erode", {{"size", size}}, negated), negated);
    for (size_t index = 0; index < dilated.size(); ++index) EXPECT_EQ(dilated[index], -eroded[index]);
  }
}

TEST(MorphologyOps, DilatingAnImpulseGivesACube) {
  Volume volume = makeVolume({9, 9, 9}, [](int64_t x, int64_t y, int64_t z) { return x == 4 && y == 4 && z == 2 ? 7.0 : 1.0; });
  auto result = computeWhole(*makeOp("dilate", {{"size", 5.0}}, volume), volume);
  forEachVoxel(volume, [&](int64_t x, int64_t y, int64_t z) {
    bool inside = std::abs(x - 4) <= 2 && std::abs(y - 4) <= 2 && std::abs(z - 2) <= 2;
    EXPECT_EQ(valueAt(result, volume, x, y, z), inside ? 7.0f : 1.0f);
  });
  auto eroded = computeWhole(*makeOp("erode", {{"size", 3.0}}, volume), volume);
  for (float value : eroded) EXPECT_EQ(value, 1.0f);
}

}  // namespace fathom
