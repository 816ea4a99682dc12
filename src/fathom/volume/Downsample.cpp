#include "fathom/volume/Downsample.h"

#include <algorithm>
#include <string>
#include <vector>

#include "fathom/core/Error.h"
#include "fathom/core/Parallel.h"

namespace fathom {

Volume downsample(const Volume& volume, int factor) {
  if (factor < 1) throw ParameterError("downsample: factor must be at least 1 (got " + std::to_string(factor) + ")");
  const Grid& fine = volume.grid();
  Grid coarse = fine;
  for (int axis = 0; axis < 3; ++axis) {
    coarse.dims[axis] = (fine.dims[axis] + factor - 1) / factor;
    coarse.spacing[axis] = fine.spacing[axis] * factor;
  }
  // Voxel 0 of the coarse grid sits at the center of fine voxels 0..factor-1 along each axis.
  const double shift = (factor - 1) / 2.0;
  for (int row = 0; row < 3; ++row) {
    double offset = 0;
    for (int axis = 0; axis < 3; ++axis) offset += fine.direction[size_t(row * 3 + axis)] * shift * fine.spacing[axis];
    coarse.origin[row] += offset;
  }
  Volume result(coarse, volume.channelCount(), VoxelType::F32);
  result.metadata = volume.metadata;
  const Index3 dims = fine.dims;
  for (int channel = 0; channel < volume.channelCount(); ++channel) {
    const float* source = volume.channel(channel).data();
    float* target = result.channel(channel).data();
    parallelFor(0, coarse.dims.z, 1, [&](int64_t z0, int64_t z1) {
      std::vector<double> sums(size_t(coarse.dims.x));
      std::vector<int64_t> counts(size_t(coarse.dims.x));
      for (int64_t z = z0; z < z1; ++z)
        for (int64_t y = 0; y < coarse.dims.y; ++y) {
          std::fill(sums.begin(), sums.end(), 0.0);
          std::fill(counts.begin(), counts.end(), 0);
          for (int64_t fz = z * factor; fz < std::min(dims.z, (z + 1) * factor); ++fz)
            for (int64_t fy = y * factor; fy < std::min(dims.y, (y + 1) * factor); ++fy) {
              const float* row = source + fine.index(0, fy, fz);
              for (int64_t fx = 0; fx < dims.x; ++fx) {
                sums[size_t(fx / factor)] += row[fx];
                ++counts[size_t(fx / factor)];
              }
            }
          float* out = target + coarse.index(0, y, z);
          for (int64_t x = 0; x < coarse.dims.x; ++x) out[x] = float(sums[size_t(x)] / double(counts[size_t(x)]));
        }
    });
  }
  return result;
}

}  // namespace fathom
