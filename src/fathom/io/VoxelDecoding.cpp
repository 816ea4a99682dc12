#include "fathom/io/VoxelDecoding.h"

#include <vector>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"

namespace fathom {

Volume allocateVolume(const Grid& grid, int channels, VoxelType storedType, const std::string& file) {
  if (grid.dims.x <= 0 || grid.dims.y <= 0 || grid.dims.z <= 0)
    throw InputError(file + ": dimensions must be positive, got " + std::to_string(grid.dims.x) + " x " +
                     std::to_string(grid.dims.y) + " x " + std::to_string(grid.dims.z));
  if (channels <= 0) throw InputError(file + ": the number of channels must be positive");
  uint64_t bytes = checkedProduct({uint64_t(grid.dims.x), uint64_t(grid.dims.y), uint64_t(grid.dims.z),
                                   uint64_t(channels), sizeof(float)},
                                  file);
  checkAllocation(bytes, file);
  try {
    return Volume(grid, channels, storedType);
  } catch (const OutOfMemoryError& error) {
    throw OutOfMemoryError(file + ": " + error.what());
  } catch (const InputError& error) {
    throw InputError(file + ": " + error.what());
  } catch (const std::bad_alloc&) {
    throw OutOfMemoryError(file + ": not enough memory for the volume");
  }
}

uint64_t payloadBytes(Index3 dims, int channels, VoxelType type, const std::string& file) {
  if (dims.x <= 0 || dims.y <= 0 || dims.z <= 0 || channels <= 0)
    throw InputError(file + ": dimensions must be positive");
  return checkedProduct({uint64_t(dims.x), uint64_t(dims.y), uint64_t(dims.z), uint64_t(channels),
                         uint64_t(bytesPerVoxel(type))},
                        file);
}

void requirePayload(uint64_t available, uint64_t expected, const std::string& file) {
  if (available < expected)
    throw InputError(file + ": truncated: the header describes " + std::to_string(expected) +
                     " bytes of voxel data but only " + std::to_string(available) + " are present");
}

void decodeChannel(Volume& volume, int channel, std::span<const uint8_t> bytes, VoxelType type, bool bigEndian,
                   int64_t firstVoxel) {
  size_t voxelBytes = bytesPerVoxel(type);
  int64_t count = int64_t(bytes.size() / voxelBytes);
  auto target = volume.channel(channel);
  if (firstVoxel < 0 || firstVoxel + count > int64_t(target.size()))
    throw Error("decodeChannel: block exceeds the volume");
  parallelFor(0, count, 1 << 16, [&](int64_t begin, int64_t end) {
    convertToFloat(type, bytes.data() + size_t(begin) * voxelBytes, size_t(end - begin), bigEndian,
                   target.data() + firstVoxel + begin);
  });
}

void decodeInterleaved(Volume& volume, std::span<const uint8_t> bytes, VoxelType type, bool bigEndian,
                       int64_t firstVoxel) {
  int channels = volume.channelCount();
  if (channels == 1) return decodeChannel(volume, 0, bytes, type, bigEndian, firstVoxel);
  size_t voxelBytes = bytesPerVoxel(type);
  int64_t count = int64_t(bytes.size() / (voxelBytes * size_t(channels)));
  if (firstVoxel < 0 || firstVoxel + count > volume.voxelCount())
    throw Error("decodeInterleaved: block exceeds the volume");
  std::vector<float*> targets;
  for (int channel = 0; channel < channels; ++channel) targets.push_back(volume.channel(channel).data() + firstVoxel);
  parallelFor(0, count, 1 << 14, [&](int64_t begin, int64_t end) {
    std::vector<float> values(size_t(end - begin) * size_t(channels));
    convertToFloat(type, bytes.data() + size_t(begin) * voxelBytes * size_t(channels), values.size(), bigEndian,
                   values.data());
    for (int64_t voxel = begin; voxel < end; ++voxel)
      for (int channel = 0; channel < channels; ++channel)
        targets[size_t(channel)][voxel] = values[size_t(voxel - begin) * size_t(channels) + size_t(channel)];
  });
}

void applyRescale(Volume& volume, double slope, double intercept) {
  if (slope == 1.0 && intercept == 0.0) return;
  for (int channel = 0; channel < volume.channelCount(); ++channel) {
    auto values = volume.channel(channel);
    parallelFor(0, int64_t(values.size()), 1 << 16, [&](int64_t begin, int64_t end) {
      for (int64_t index = begin; index < end; ++index)
        values[size_t(index)] = float(double(values[size_t(index)]) * slope + intercept);
    });
  }
}

}  // namespace fathom
