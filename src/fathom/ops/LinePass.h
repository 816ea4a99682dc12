#pragma once
// Separable neighborhood operations (gaussian, mean, dilate/erode) as three 1D passes, streamed
// through a ring of slices so that no volume-sized temporary is ever allocated. Internal to ops/.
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

// Runs passes x, y (per input slice) and z (from a ring of 2rz+1 filtered slices) from input to
// output; kernelFor(axis) returns the line kernel of that axis.
template <class KernelForAxis>
void separablePasses(const ConstBlock& input, const Block& output, Index3 radius, const KernelForAxis& kernelFor) {
  const Box& in = input.box;
  const Box& out = output.box;
  if (out.empty()) return;
  const auto kernelX = kernelFor(0);
  const auto kernelY = kernelFor(1);
  const auto kernelZ = kernelFor(2);
  const int64_t width = out.size().x, height = out.size().y, inHeight = in.size().y;
  const int64_t ringSize = 2 * radius.z + 1;
  const int64_t sliceSize = width * height;
  // Each task streams a run of output slices; runs are long enough that recomputing the 2rz
  // filtered slices around each run costs little.
  const int64_t slices = out.size().z;
  const int64_t runs = std::clamp<int64_t>(slices / std::max<int64_t>(16, 4 * radius.z), 1, 2 * int64_t(threadCount()));
  parallelFor(0, runs, 1, [&](int64_t runBegin, int64_t runEnd) {
    for (int64_t run = runBegin; run < runEnd; ++run) {
      const int64_t z0 = out.lower.z + slices * run / runs, z1 = out.lower.z + slices * (run + 1) / runs;
      float* ring = scratch(ScratchSlot::Ring, size_t(ringSize * sliceSize));
      float* passX = scratch(ScratchSlot::Plane, size_t(width * inHeight));
      float* padded = scratch(ScratchSlot::Row, size_t(width + 2 * radius.x));
      std::vector<const float*> taps(size_t(2 * std::max({radius.x, radius.y, radius.z}) + 1));
      auto slot = [&](int64_t z) { return ring + ((z - in.lower.z) % ringSize) * sliceSize; };
      const int64_t first = std::max(z0 - radius.z, in.lower.z);
      int64_t next = first;  // next input slice to filter in x and y
      for (int64_t z = z0; z < z1; ++z) {
        for (const int64_t last = std::min(z + radius.z, in.upper.z - 1); next <= last; ++next) {
          for (int64_t y = in.lower.y; y < in.upper.y; ++y) {
            const float* row = &input.at(in.lower.x, y, next);
            padRow(row, in.size().x, out.lower.x - radius.x - in.lower.x, width + 2 * radius.x, padded);
            for (int64_t d = 0; d <= 2 * radius.x; ++d) taps[size_t(d)] = padded + d;
            kernelX(taps.data(), passX + (y - in.lower.y) * width, width);
          }
          float* target = slot(next);
          for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
            for (int64_t d = 0; d <= 2 * radius.y; ++d)
              taps[size_t(d)] = passX + (std::clamp(y + d - radius.y, in.lower.y, in.upper.y - 1) - in.lower.y) * width;
            kernelY(taps.data(), target + (y - out.lower.y) * width, width);
          }
        }
        for (int64_t y = 0; y < height; ++y) {
          for (int64_t d = 0; d <= 2 * radius.z; ++d)
            taps[size_t(d)] = slot(std::clamp(z + d - radius.z, in.lower.z, in.upper.z - 1)) + y * width;
          kernelZ(taps.data(), &output.at(out.lower.x, out.lower.y + y, z), width);
        }
      }
    }
  });
}

}  // namespace fathom::detail
