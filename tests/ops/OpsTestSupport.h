#pragma once
// Running one operation the way the engine will: on the whole volume, or brick by brick with each
// brick's input (its box grown by the radius, clipped to the volume) copied into its own buffer.
#include <algorithm>
#include <string>
#include <vector>

#include "TestData.h"
#include "fathom/ops/OperationRegistry.h"

namespace fathom::test {

inline SourceInfo sourceOf(const Volume& volume) {
  SourceInfo source;
  source.grid = volume.grid();
  auto values = volume.channel(0);
  source.min = *std::min_element(values.begin(), values.end());
  source.max = *std::max_element(values.begin(), values.end());
  return source;
}

inline std::unique_ptr<Operation> makeOp(const std::string& name, const ParamMap& params, const Volume& volume) {
  return createOperation(name, params, sourceOf(volume), "step 1 (" + name + ")");
}

inline std::vector<float> computeWhole(Operation& op, const Volume& volume) {
  if (op.needsWholeInput()) op.prepare(volume.block(0));
  std::vector<float> result(size_t(volume.voxelCount()));
  op.compute(volume.block(0), Block{volume.grid().bounds(), result.data()});
  return result;
}

// Computes `region` of the result from a copy of only the input the contract promises.
inline std::vector<float> computeRegion(const Operation& op, const Volume& volume, const Box& region) {
  Box inputBox = region.grown(op.radius()).intersected(volume.grid().bounds());
  std::vector<float> input(size_t(inputBox.voxelCount()));
  for (int64_t z = inputBox.lower.z; z < inputBox.upper.z; ++z)
    for (int64_t y = inputBox.lower.y; y < inputBox.upper.y; ++y)
      for (int64_t x = inputBox.lower.x; x < inputBox.upper.x; ++x)
        input[size_t(inputBox.offset({x, y, z}))] = volume.at(x, y, z);
  std::vector<float> output(size_t(region.voxelCount()), -12345.0f);
  op.compute(ConstBlock{inputBox, input.data()}, Block{region, output.data()});
  return output;
}

inline std::vector<float> computeBricked(Operation& op, const Volume& volume, Index3 brick) {
  if (op.needsWholeInput()) op.prepare(volume.block(0));
  Index3 dims = volume.dims();
  std::vector<float> result(size_t(volume.voxelCount()));
  for (int64_t z = 0; z < dims.z; z += brick.z)
    for (int64_t y = 0; y < dims.y; y += brick.y)
      for (int64_t x = 0; x < dims.x; x += brick.x) {
        Box region = Box{{x, y, z}, {x + brick.x, y + brick.y, z + brick.z}}.intersected(volume.grid().bounds());
        auto values = computeRegion(op, volume, region);
        for (int64_t rz = region.lower.z; rz < region.upper.z; ++rz)
          for (int64_t ry = region.lower.y; ry < region.upper.y; ++ry)
            for (int64_t rx = region.lower.x; rx < region.upper.x; ++rx)
              result[size_t(volume.grid().index(rx, ry, rz))] = values[size_t(region.offset({rx, ry, rz}))];
      }
  return result;
}

inline float valueAt(const std::vector<float>& values, const Volume& volume, int64_t x, int64_t y, int64_t z) {
  return values[size_t(volume.grid().index(x, y, z))];
}

}  // namespace fathom::test
