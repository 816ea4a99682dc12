#pragma once
// One input row along x, padded by clamping to the edge: the form every neighborhood kernel along
// x reads. Internal to ops/.
#include <algorithm>
#include <cstdint>

namespace fathom::detail {

// out[i] = row[clamp(start + i, 0, width - 1)] for i in [0, count): the part inside the row is
// copied, the edge voxels repeated on either side (one copy and two fills, not a clamp per voxel).
// `row` holds `width` > 0 values at x = 0 .. width - 1; `start` may be negative.
inline void padRow(const float* row, int64_t width, int64_t start, int64_t count, float* out) {
  const int64_t inside0 = std::clamp<int64_t>(-start, 0, count);
  const int64_t inside1 = std::clamp<int64_t>(width - start, inside0, count);
  std::fill(out, out + inside0, row[0]);
  std::copy(row + (start + inside0), row + (start + inside1), out + inside0);
  std::fill(out + inside1, out + count, row[width - 1]);
}

}  // namespace fathom::detail
