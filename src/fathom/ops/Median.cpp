#include "fathom/ops/Median.h"

#include <algorithm>
#include <vector>

#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& Median::describe() {
  static const OperationInfo info{
      "median",
      OperationKind::Neighborhood,
      "median of the size x size x size neighborhood (removes shot noise, keeps edges)",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 3, .maximum = 7,
                 .oddOnly = true, .unit = "voxels", .help = "edge length of the cube: 3, 5 or 7"}}};
  return info;
}

Median::Median(ParamSet params, const SourceInfo&) : size_(params.integer("size")) { params_ = std::move(params); }

void Median::compute(const ConstBlock& input, const Block& output) const {
  const Box& in = input.box;
  const Box& out = output.box;
  const int64_t half = size_ / 2;
  const size_t count = size_t(size_) * size_ * size_;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    std::vector<float> window(count);
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y)
        for (int64_t x = out.lower.x; x < out.upper.x; ++x) {
          size_t index = 0;
          for (int64_t dz = -half; dz <= half; ++dz)
            for (int64_t dy = -half; dy <= half; ++dy)
              for (int64_t dx = -half; dx <= half; ++dx)
                window[index++] = input.at(std::clamp(x + dx, in.lower.x, in.upper.x - 1),
                                           std::clamp(y + dy, in.lower.y, in.upper.y - 1),
                                           std::clamp(z + dz, in.lower.z, in.upper.z - 1));
          std::nth_element(window.begin(), window.begin() + count / 2, window.end());
          output.at(x, y, z) = window[count / 2];
        }
  });
}

}  // namespace fathom
