#pragma once
// Volumes with known boundaries for the analysis tests: constant-intensity objects blurred by a
// known Gaussian (computed exactly, not by a filter under test), plus Gaussian noise.
#include <cmath>
#include <random>
#include <vector>

#include "TestData.h"

namespace fathom::test {

// A ball of radius `radius` (voxel units, centered at `center`) blurred by an isotropic Gaussian
// of standard deviation `blur`, evaluated at distance r from the center: the exact convolution of
// the ball's indicator with the Gaussian (radial integral in closed form).
inline double blurredBall(double r, double radius, double blur) {
  const double root2 = std::sqrt(2.0);
  r = std::max(r, 1e-9);
  double a = (radius - r) / (root2 * blur), b = (radius + r) / (root2 * blur);
  return 0.5 * (std::erf(a) + std::erf(b)) -
         blur / (r * std::sqrt(2 * M_PI)) * (std::exp(-a * a) - std::exp(-b * b));
}

// A box [lower, upper) (continuous voxel coordinates; voxel i covers [i, i+1)) blurred by a
// Gaussian: a product of one-dimensional erf steps, exact.
inline double blurredBox(double x, double y, double z, const double lower[3], const double upper[3], double blur) {
  double position[3] = {x + 0.5, y + 0.5, z + 0.5};
  double value = 1;
  for (int axis = 0; axis < 3; ++axis)
    value *= 0.5 * (std::erf((upper[axis] - position[axis]) / (std::sqrt(2.0) * blur)) -
                    std::erf((lower[axis] - position[axis]) / (std::sqrt(2.0) * blur)));
  return value;
}

struct Ball {
  double cx, cy, cz, radius, contrast;  // adds `contrast` inside
};

// background + the sum of blurred balls + noise of standard deviation `noise`.
inline Volume makeBalls(Index3 dims, double background, const std::vector<Ball>& balls, double blur, double noise,
                        uint32_t seed = 7) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  return makeVolume(dims, [&](int64_t x, int64_t y, int64_t z) {
    double value = background;
    for (const Ball& ball : balls) {
      double r = std::sqrt((x - ball.cx) * (x - ball.cx) + (y - ball.cy) * (y - ball.cy) + (z - ball.cz) * (z - ball.cz));
      value += ball.contrast * blurredBall(r, ball.radius, blur);
    }
    return value + noise * gaussian(generator);
  });
}

// Nested boxes: `levels` intensities, each box inset by `inset` voxels from the previous one
// (edges at whole-voxel positions: the worst case for a detector that picks whole voxels).
inline Volume makeNestedBoxes(int size, const std::vector<double>& levels, double inset, double blur, double noise,
                              uint32_t seed = 11) {
  std::mt19937 generator(seed);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  return makeVolume({size, size, size}, [&](int64_t x, int64_t y, int64_t z) {
    double value = levels[0];
    for (size_t level = 1; level < levels.size(); ++level) {
      double margin = inset * double(level);
      double lower[3] = {margin, margin, margin}, upper[3] = {size - margin, size - margin, size - margin};
      value += (levels[level] - levels[level - 1]) * blurredBox(double(x), double(y), double(z), lower, upper, blur);
    }
    return value + noise * gaussian(generator);
  });
}

}  // namespace fathom::test
