#include "fathom/ops/TableOperation.h"

#include "fathom/core/Parallel.h"

namespace fathom {

void TableOperation::compute(const ConstBlock& input, const Block& output) const {
  const Box& out = output.box;
  const int64_t width = out.size().x;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        const float* source = &input.at(out.lower.x, y, z);
        float* target = &output.at(out.lower.x, y, z);
        for (int64_t x = 0; x < width; ++x) target[x] = table_.apply(source[x]);
      }
  });
}

}  // namespace fathom
