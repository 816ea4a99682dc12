#include "fathom/ops/LaplacianSharpen.h"

#include <algorithm>
#include <vector>

#include "fathom/core/Parallel.h"

namespace fathom {

const OperationInfo& LaplacianSharpen::describe() {
  static const OperationInfo info{
      "laplacian_sharpen",
      OperationKind::Neighborhood,
      "sharpen by subtracting the 6-neighbor Laplacian: V - strength * Laplacian(V)",
      {ParamSpec{.name = "strength", .type = ParamType::Number, .defaultValue = 0.5, .minimum = 0, .maximum = 16,
                 .help = "c in V - c * Laplacian(V); 0 leaves the volume unchanged"}}};
  return info;
}

LaplacianSharpen::LaplacianSharpen(ParamSet params, const SourceInfo&) : strength_(float(params.number("strength"))) {
  params_ = std::move(params);
}

void LaplacianSharpen::compute(const ConstBlock& input, const Block& output) const {
  const Box& in = input.box;
  const Box& out = output.box;
  const int64_t width = out.size().x;
  const float strength = strength_;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    std::vector<float> padded(size_t(width + 2));
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        for (int64_t i = 0; i < width + 2; ++i)
          padded[size_t(i)] = input.at(std::clamp(out.lower.x - 1 + i, in.lower.x, in.upper.x - 1), y, z);
        const float* center = padded.data() + 1;
        const float* south = &input.at(out.lower.x, std::max(y - 1, in.lower.y), z);
        const float* north = &input.at(out.lower.x, std::min(y + 1, in.upper.y - 1), z);
        const float* below = &input.at(out.lower.x, y, std::max(z - 1, in.lower.z));
        const float* above = &input.at(out.lower.x, y, std::min(z + 1, in.upper.z - 1));
        float* target = &output.at(out.lower.x, y, z);
        for (int64_t i = 0; i < width; ++i) {
          float value = center[i];
          float laplacian = (center[i - 1] + center[i + 1] - 2 * value) + (south[i] + north[i] - 2 * value) +
                            (below[i] + above[i] - 2 * value);
          target[i] = value - strength * laplacian;
        }
      }
  });
}

}  // namespace fathom
