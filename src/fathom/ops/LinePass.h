#pragma once
// Separable neighborhood operations (gaussian, mean) as three 1D passes, streamed through a ring
// of rows so that no volume-sized (or even slice-sized) temporary is ever allocated. Internal to ops/.
//
// A line kernel sees, for one output row of n voxels along x, the 2r+1 taps of the pass:
// taps[d][i] is the input at offset d - r along the pass axis from output voxel i, already clamped
// to the source box (== clamped to the volume, see Operation::compute). Kernels loop over d outside
// and i inside, so the compiler vectorizes the inner loop over contiguous x. Every output voxel is
// computed by the same arithmetic whatever the box, so bricks equal the whole volume bit for bit.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "fathom/core/Parallel.h"
#include "fathom/ops/RowPadding.h"
#include "fathom/ops/Scratch.h"
#include "fathom/volume/Block.h"

namespace fathom::detail {

// Runs passes z, y and x row by row from input to output; kernelFor(axis) returns the line kernel
// of that axis. Each output row takes the z pass of the input rows it needs (kept in a ring of
// 2ry+1 rows), their y pass, and the x pass of that row padded. All buffers are a few rows, so
// they stay in the first-level cache; the order of the passes is scipy's (its axis 0 is our z).
// Slices-then-rows, as before, needed whole filtered planes (1 MiB for a 256^2 slice ring of
// three) that ran from the second-level cache or beyond (mean 3 at 2 threads: 17-19 ms then,
// 13-14 ms now, with the mean's reciprocal).
// finishRow(y, z, row, width), when given, runs on each output row right after its x pass, while
// the row is still in the first-level cache (unsharp combines it with the input there).
template <class KernelForAxis, class FinishRow>
void separablePasses(const ConstBlock& input, const Block& output, Index3 radius, const KernelForAxis& kernelFor,
                     const FinishRow& finishRow) {
  const Box& in = input.box;
  const Box& out = output.box;
  if (out.empty()) return;
  const auto kernelX = kernelFor(0);
  const auto kernelY = kernelFor(1);
  const auto kernelZ = kernelFor(2);
  const int64_t inWidth = in.size().x, width = out.size().x;
  const int64_t ringRows = 2 * radius.y + 1;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    float* ring = scratch(ScratchSlot::Ring, size_t(ringRows * inWidth));
    float* passY = scratch(ScratchSlot::Row, size_t(inWidth));
    float* padded = scratch(ScratchSlot::RowB, size_t(width + 2 * radius.x));
    std::vector<const float*> taps(size_t(2 * std::max({radius.x, radius.y, radius.z}) + 1));
    auto slot = [&](int64_t y) { return ring + ((y - in.lower.y) % ringRows) * inWidth; };
    for (int64_t z = z0; z < z1; ++z) {
      int64_t next = std::max(out.lower.y - radius.y, in.lower.y);  // next input row to pass along z
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        for (const int64_t last = std::min(y + radius.y, in.upper.y - 1); next <= last; ++next) {
          for (int64_t d = 0; d <= 2 * radius.z; ++d)
            taps[size_t(d)] = &input.at(in.lower.x, next, std::clamp(z + d - radius.z, in.lower.z, in.upper.z - 1));
          kernelZ(taps.data(), slot(next), inWidth);
        }
        for (int64_t d = 0; d <= 2 * radius.y; ++d)
          taps[size_t(d)] = slot(std::clamp(y + d - radius.y, in.lower.y, in.upper.y - 1));
        kernelY(taps.data(), passY, inWidth);
        padRow(passY, inWidth, out.lower.x - radius.x - in.lower.x, width + 2 * radius.x, padded);
        for (int64_t d = 0; d <= 2 * radius.x; ++d) taps[size_t(d)] = padded + d;
        float* row = &output.at(out.lower.x, y, z);
        kernelX(taps.data(), row, width);
        finishRow(y, z, row, width);
      }
    }
  });
}

template <class KernelForAxis>
void separablePasses(const ConstBlock& input, const Block& output, Index3 radius, const KernelForAxis& kernelFor) {
  separablePasses(input, output, radius, kernelFor, [](int64_t, int64_t, float*, int64_t) {});
}

}  // namespace fathom::detail
