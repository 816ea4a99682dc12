#include "fathom/volume/Volume.h"

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"

namespace fathom {

Volume::Volume(Grid grid, int channelCount, VoxelType storedType)
    : grid_(std::move(grid)), storedType_(storedType) {
  if (grid_.dims.x <= 0 || grid_.dims.y <= 0 || grid_.dims.z <= 0)
    throw InputError("volume dimensions must be positive, got " + std::to_string(grid_.dims.x) + "x" +
                     std::to_string(grid_.dims.y) + "x" + std::to_string(grid_.dims.z));
  if (channelCount <= 0) throw InputError("a volume needs at least one channel");
  uint64_t bytes = checkedProduct({uint64_t(grid_.dims.x), uint64_t(grid_.dims.y), uint64_t(grid_.dims.z),
                                   uint64_t(channelCount), sizeof(float)},
                                  "volume");
  checkAllocation(bytes, "volume of " + std::to_string(grid_.dims.x) + "x" + std::to_string(grid_.dims.y) + "x" +
                             std::to_string(grid_.dims.z) + "x" + std::to_string(channelCount));
  channels_.reserve(size_t(channelCount));
  for (int channel = 0; channel < channelCount; ++channel) channels_.emplace_back(size_t(grid_.voxelCount()));
}

std::span<float> Volume::channel(int index) {
  if (index < 0 || index >= channelCount())
    throw ParameterError("channel " + std::to_string(index) + " does not exist (the volume has " +
                         std::to_string(channelCount()) + ")");
  return {channels_[size_t(index)].data(), channels_[size_t(index)].size()};
}

std::span<const float> Volume::channel(int index) const {
  return const_cast<Volume*>(this)->channel(index);
}

Volume Volume::extractChannel(int index) const {
  (void)channel(index);  // a channel that does not exist is a ParameterError
  Volume result;
  result.grid_ = grid_;
  result.storedType_ = storedType_;
  result.metadata = metadata;
  result.channels_.push_back(channels_[size_t(index)]);
  return result;
}

uint64_t Volume::memoryBytes() const { return uint64_t(voxelCount()) * channels_.size() * sizeof(float); }

uint64_t Volume::storedBytes() const {
  return uint64_t(voxelCount()) * channels_.size() * bytesPerVoxel(storedType_);
}

}  // namespace fathom
