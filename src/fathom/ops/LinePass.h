#pragma once
// One 1D pass of a separable neighborhood operation along an axis: the building block of
// gaussian, mean, dilate/erode and the Sobel gradient. Internal to ops/.
//
// A line kernel sees, for one output row of n voxels along x, the 2r+1 taps of the pass:
// taps[d][i] is the input at offset d - r along the pass axis from output voxel i, already clamped
// to the source box (== clamped to the volume, see Operation::compute). Kernels loop over d outside
// and i inside, so the compiler vectorizes the inner loop over contiguous x.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "fathom/core/Parallel.h"
#include "fathom/volume/Block.h"

namespace fathom::detail {

// Writes every row of dst.box. Along the two other axes dst.box must lie inside src.box; along
// `axis`, src.box must cover dst.box grown by `radius` clipped to the volume.
template <class LineKernel>
void linePass(const ConstBlock& src, const Block& dst, int axis, int64_t radius, const LineKernel& kernel) {
  const Box& out = dst.box;
  if (out.empty()) return;
  const int64_t width = out.size().x;
  const int64_t taps = 2 * radius + 1;
  // Tasks are (y chunk, z chunk) tiles; inside a tile z varies slowest so that a z pass reuses the
  // source rows of the previous slice while they are still in cache.
  const int64_t rowsPerTile = 8, slicesPerTile = 16;
  const int64_t tilesY = (out.size().y + rowsPerTile - 1) / rowsPerTile;
  const int64_t tilesZ = (out.size().z + slicesPerTile - 1) / slicesPerTile;
  parallelFor(0, tilesY * tilesZ, 1, [&](int64_t tileBegin, int64_t tileEnd) {
    std::vector<const float*> tapRows(static_cast<size_t>(taps));
    std::vector<float> padded(axis == 0 ? size_t(width + 2 * radius) : 0);
    for (int64_t tile = tileBegin; tile < tileEnd; ++tile) {
      const int64_t y0 = out.lower.y + (tile % tilesY) * rowsPerTile, y1 = std::min(out.upper.y, y0 + rowsPerTile);
      const int64_t z0 = out.lower.z + (tile / tilesY) * slicesPerTile, z1 = std::min(out.upper.z, z0 + slicesPerTile);
      for (int64_t z = z0; z < z1; ++z)
        for (int64_t y = y0; y < y1; ++y) {
          if (axis == 0) {
            const float* row = &src.at(src.box.lower.x, y, z);
            for (int64_t i = 0; i < width + 2 * radius; ++i) {
              int64_t x = std::clamp(out.lower.x - radius + i, src.box.lower.x, src.box.upper.x - 1);
              padded[size_t(i)] = row[x - src.box.lower.x];
            }
            for (int64_t d = 0; d < taps; ++d) tapRows[size_t(d)] = padded.data() + d;
          } else {
            for (int64_t d = 0; d < taps; ++d) {
              int64_t ty = y, tz = z;
              if (axis == 1) ty = std::clamp(y + d - radius, src.box.lower.y, src.box.upper.y - 1);
              else tz = std::clamp(z + d - radius, src.box.lower.z, src.box.upper.z - 1);
              tapRows[size_t(d)] = &src.at(out.lower.x, ty, tz);
            }
          }
          kernel(tapRows.data(), &dst.at(out.lower.x, y, z), width);
        }
    }
  });
}

// A box holding `box` with its extent along `axis` replaced by `along`'s.
inline Box withAxisOf(const Box& box, const Box& along, int axis) {
  Box result = box;
  result.lower[axis] = along.lower[axis];
  result.upper[axis] = along.upper[axis];
  return result;
}

// Runs three passes x, y, z (each kernel a function of the axis) from input to output, through two
// temporary blocks: x over (out.x, in.y, in.z), y over (out.x, out.y, in.z), z into output.
template <class KernelForAxis>
void separablePasses(const ConstBlock& input, const Block& output, Index3 radius, const KernelForAxis& kernelFor) {
  const Box& in = input.box;
  const Box& out = output.box;
  Box boxX = withAxisOf(in, out, 0);
  std::vector<float> bufferX(size_t(boxX.voxelCount()));
  Block blockX{boxX, bufferX.data()};
  linePass(input, blockX, 0, radius.x, kernelFor(0));
  Box boxY = withAxisOf(boxX, out, 1);
  std::vector<float> bufferY(size_t(boxY.voxelCount()));
  Block blockY{boxY, bufferY.data()};
  linePass(asConst(blockX), blockY, 1, radius.y, kernelFor(1));
  linePass(asConst(blockY), output, 2, radius.z, kernelFor(2));
}

}  // namespace fathom::detail
