#pragma once
// Shared by the pipeline tests: sample parameters for every operation, chains, and bit-exact
// comparison of float volumes.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "fathom/ops/OperationRegistry.h"
#include "fathom/pipeline/Evaluation.h"
#include "fathom/pipeline/Chain.h"

namespace fathom::test {

// A step of `op` with parameters that do something visible on values in [0, 1] (required ones
// included). Operations not listed here run with their defaults.
inline TransferStep sampleStep(const std::string& op, int variant = 0) {
  const double v = variant;
  if (op == "intensity_map") return {op, {{"points", ControlPoints{{0.2, 0}, {0.5 + 0.1 * v, 0.9}, {0.9, 1}}}}};
  if (op == "window") return {op, {{"low", 0.2 + 0.05 * v}, {"high", 0.8}}};
  if (op == "threshold") return {op, {{"low", 0.3 + 0.05 * v}, {"high", 0.7}}};
  if (op == "equalize") return {op, {{"bins", 64.0 + 64 * v}}};
  if (op == "gaussian") return {op, {{"sigma", 1.0 + 0.5 * v}}};
  if (op == "mean") return {op, {{"size", 3.0 + 2 * (variant % 2)}}};
  if (op == "median") return {op, {{"size", 3.0}}};
  if (op == "laplacian_sharpen") return {op, {{"strength", 0.5 + 0.25 * v}}};
  if (op == "unsharp") return {op, {{"k", 1.5 + 0.5 * v}}};
  if (op == "diffusion") return {op, {{"conductance", 0.2 + 0.1 * v}, {"iterations", 2.0 + v}}};
  if (op == "dilate" || op == "erode") return {op, {{"size", 3.0}}};
  return {op, {}};
}

inline std::vector<std::string> allOperationNames() {
  std::vector<std::string> names;
  for (const auto* info : allOperations()) names.push_back(info->name);
  return names;
}

// Number of voxels whose float bits differ, without reporting them.
inline int64_t countDifferences(std::span<const float> a, std::span<const float> b) {
  int64_t differences = 0;
  for (size_t index = 0; index < std::min(a.size(), b.size()); ++index)
    differences += std::memcmp(&a[index], &b[index], 4) != 0;
  return differences;
}

// Number of voxels whose float bits differ (NaNs compare by bits too), with the first one reported.
inline int64_t bitDifferences(std::span<const float> expected, std::span<const float> actual, const std::string& what) {
  if (expected.size() != actual.size()) {
    ADD_FAILURE() << what << ": sizes differ";
    return -1;
  }
  int64_t differences = 0;
  for (size_t index = 0; index < expected.size(); ++index) {
    uint32_t a, b;
    std::memcpy(&a, &expected[index], 4);
    std::memcpy(&b, &actual[index], 4);
    if (a != b) {
      if (differences == 0)
        ADD_FAILURE() << what << ": first difference at index " << index << ": " << expected[index] << " vs "
                      << actual[index];
      ++differences;
    }
  }
  return differences;
}

// The values of `box` cut out of a whole-volume array.
inline std::vector<float> cut(std::span<const float> whole, const Grid& grid, const Box& box) {
  std::vector<float> values;
  values.reserve(size_t(box.voxelCount()));
  for (int64_t z = box.lower.z; z < box.upper.z; ++z)
    for (int64_t y = box.lower.y; y < box.upper.y; ++y)
      for (int64_t x = box.lower.x; x < box.upper.x; ++x) values.push_back(whole[size_t(grid.index(x, y, z))]);
  return values;
}

inline Box randomBox(std::mt19937& random, Index3 dims) {
  Box box;
  for (int axis = 0; axis < 3; ++axis) {
    std::uniform_int_distribution<int64_t> pick(0, dims[axis] - 1);
    int64_t a = pick(random), b = pick(random);
    box.lower[axis] = std::min(a, b);
    box.upper[axis] = std::max(a, b) + 1;
  }
  return box;
}

}  // namespace fathom::test
