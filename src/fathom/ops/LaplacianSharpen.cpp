#include "fathom/ops/LaplacianSharpen.h"

#include <algorithm>

#include "fathom/core/Parallel.h"
#include "fathom/ops/RowPadding.h"

namespace fathom {

namespace {
// Output voxels from the center row (whose voxels -1 and `width` are read too) and the four
// neighbor rows; __restrict lets the compiler vectorize without runtime overlap checks (the
// output is another buffer).
void sharpenRow(const float* __restrict center, const float* __restrict south, const float* __restrict north,
                const float* __restrict below, const float* __restrict above, float* __restrict target, int64_t width,
                float strength) {
  for (int64_t i = 0; i < width; ++i) {
    float value = center[i];
    float laplacian =
        (center[i - 1] + center[i + 1] - 2 * value) + (south[i] + north[i] - 2 * value) + (below[i] + above[i] - 2 * value);
    target[i] = value - strength * laplacian;
  }
}
}  // namespace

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
  // Voxels [first, last) of the row have both x neighbors inside the input row and read the row
  // in place; the one or two at a volume edge take theirs from a clamped copy of three voxels.
  // Copying every row padded, as before, cost a fifth of the time (5.8 against 7.3 ms, 256^3).
  const int64_t first = out.lower.x - 1 < in.lower.x ? 1 : 0;
  const int64_t last = std::max(first, out.upper.x + 1 > in.upper.x ? width - 1 : width);
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        const float* center = &input.at(out.lower.x, y, z);
        const float* south = &input.at(out.lower.x, std::max(y - 1, in.lower.y), z);
        const float* north = &input.at(out.lower.x, std::min(y + 1, in.upper.y - 1), z);
        const float* below = &input.at(out.lower.x, y, std::max(z - 1, in.lower.z));
        const float* above = &input.at(out.lower.x, y, std::min(z + 1, in.upper.z - 1));
        float* target = &output.at(out.lower.x, y, z);
        sharpenRow(center + first, south + first, north + first, below + first, above + first, target + first,
                   last - first, strength);
        for (int64_t i : {int64_t(0), width - 1}) {
          if (i >= first && i < last) continue;
          float ends[3];
          detail::padRow(&input.at(in.lower.x, y, z), in.size().x, out.lower.x + i - 1 - in.lower.x, 3, ends);
          sharpenRow(ends + 1, south + i, north + i, below + i, above + i, target + i, 1, strength);
        }
      }
  });
}

}  // namespace fathom
