#include "fathom/ops/TableOperation.h"

#include "fathom/core/Parallel.h"

namespace fathom {

void TableOperation::compute(const ConstBlock& input, const Block& output) const {
  const Box& out = output.box;
  const int64_t width = out.size().x;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    for (int64_t z = z0; z < z1; ++z)
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        table_.applyRow(&input.at(out.lower.x, y, z), &output.at(out.lower.x, y, z), width);
      }
  });
}

}  // namespace fathom
