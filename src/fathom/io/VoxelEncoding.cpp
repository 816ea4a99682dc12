#include "fathom/io/VoxelEncoding.h"

#include <cstring>

#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"
#include "fathom/io/Endian.h"

namespace fathom {

std::vector<uint8_t> interleavedFloatBytes(const Volume& volume) {
  const int channels = volume.channelCount();
  const int64_t voxels = volume.voxelCount();
  uint64_t bytes = checkedProduct({uint64_t(voxels), uint64_t(channels), sizeof(float)}, "output");
  checkAllocation(bytes, "output buffer");
  std::vector<uint8_t> output(static_cast<size_t>(bytes));
  for (int channel = 0; channel < channels; ++channel) {
    auto values = volume.channel(channel);
    parallelFor(0, voxels, 1 << 16, [&](int64_t begin, int64_t end) {
      for (int64_t voxel = begin; voxel < end; ++voxel)
        storeValue<float>(output.data() + (size_t(voxel) * size_t(channels) + size_t(channel)) * sizeof(float),
                          values[size_t(voxel)], hostIsBigEndian());
    });
  }
  return output;
}

std::vector<uint8_t> planarFloatBytes(const Volume& volume) {
  const int channels = volume.channelCount();
  const int64_t voxels = volume.voxelCount();
  uint64_t bytes = checkedProduct({uint64_t(voxels), uint64_t(channels), sizeof(float)}, "output");
  checkAllocation(bytes, "output buffer");
  std::vector<uint8_t> output(static_cast<size_t>(bytes));
  for (int channel = 0; channel < channels; ++channel) {
    auto values = volume.channel(channel);
    uint8_t* target = output.data() + size_t(channel) * size_t(voxels) * sizeof(float);
    if (!hostIsBigEndian()) std::memcpy(target, values.data(), values.size_bytes());
    else
      for (int64_t voxel = 0; voxel < voxels; ++voxel) storeValue<float>(target + size_t(voxel) * 4, values[size_t(voxel)], true);
  }
  return output;
}

}  // namespace fathom
