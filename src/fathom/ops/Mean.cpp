#include "fathom/ops/Mean.h"

#include <algorithm>
#include <vector>

#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& MeanFilter::describe() {
  static const OperationInfo info{
      "mean",
      OperationKind::Neighborhood,
      "average of the size x size x size neighborhood (box filter)",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 1, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .help = "edge length of the cube averaged"}}};
  return info;
}

MeanFilter::MeanFilter(ParamSet params, const SourceInfo&) : size_(params.integer("size")) {
  params_ = std::move(params);
}

Index3 MeanFilter::radius() const {
  int64_t half = size_ / 2;
  return {half, half, half};
}

void MeanFilter::compute(const ConstBlock& input, const Block& output) const {
  // Separable: average along x, then y, then z, each pass clamping indices to the input box,
  // which equals clamping to the volume (see Operation::compute).
  const int64_t half = size_ / 2;
  const Box& in = input.box;
  const Box& out = output.box;
  // Pass 1 (x): over out.x, in.y, in.z.
  Box boxX{{out.lower.x, in.lower.y, in.lower.z}, {out.upper.x, in.upper.y, in.upper.z}};
  std::vector<float> passX(size_t(boxX.voxelCount()));
  parallelFor(in.lower.z, in.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = in.lower.y; y < in.upper.y; ++y)
        for (int64_t x = out.lower.x; x < out.upper.x; ++x) {
          double sum = 0;
          for (int64_t d = -half; d <= half; ++d)
            sum += input.at(std::clamp(x + d, in.lower.x, in.upper.x - 1), y, z);
          passX[size_t(boxX.offset({x, y, z}))] = float(sum / double(size_));
        }
  });
  Box boxY{{out.lower.x, out.lower.y, in.lower.z}, {out.upper.x, out.upper.y, in.upper.z}};
  std::vector<float> passY(size_t(boxY.voxelCount()));
  parallelFor(in.lower.z, in.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y)
        for (int64_t x = out.lower.x; x < out.upper.x; ++x) {
          double sum = 0;
          for (int64_t d = -half; d <= half; ++d)
            sum += passX[size_t(boxX.offset({x, std::clamp(y + d, in.lower.y, in.upper.y - 1), z}))];
          passY[size_t(boxY.offset({x, y, z}))] = float(sum / double(size_));
        }
  });
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y)
        for (int64_t x = out.lower.x; x < out.upper.x; ++x) {
          double sum = 0;
          for (int64_t d = -half; d <= half; ++d)
            sum += passY[size_t(boxY.offset({x, y, std::clamp(z + d, in.lower.z, in.upper.z - 1)}))];
          output.at(x, y, z) = float(sum / double(size_));
        }
  });
}

}  // namespace fathom
