#pragma once
// The one volume type: a grid, one or more channels of float32 values in the file's own units,
// the voxel type the file stored, and free-form metadata from the header.
#include <map>
#include <span>
#include <string>
#include <vector>

#include "fathom/core/Memory.h"
#include "fathom/volume/Block.h"
#include "fathom/volume/Grid.h"
#include "fathom/volume/VoxelType.h"

namespace fathom {

class Volume {
 public:
  Volume() = default;
  // Allocates zero-filled channels; throws InputError on a size overflow and OutOfMemoryError
  // when the memory is not available (checked before allocating).
  Volume(Grid grid, int channelCount, VoxelType storedType);

  const Grid& grid() const { return grid_; }
  Grid& grid() { return grid_; }
  Index3 dims() const { return grid_.dims; }
  int64_t voxelCount() const { return grid_.voxelCount(); }
  int channelCount() const { return int(channels_.size()); }
  VoxelType storedType() const { return storedType_; }
  void setStoredType(VoxelType type) { storedType_ = type; }

  std::span<float> channel(int index);
  std::span<const float> channel(int index) const;
  Block block(int index) { return {grid_.bounds(), channel(index).data()}; }
  ConstBlock block(int index) const { return {grid_.bounds(), channel(index).data()}; }

  float at(int64_t x, int64_t y, int64_t z, int channelIndex = 0) const {
    return channels_[size_t(channelIndex)][size_t(grid_.index(x, y, z))];
  }
  float& at(int64_t x, int64_t y, int64_t z, int channelIndex = 0) {
    return channels_[size_t(channelIndex)][size_t(grid_.index(x, y, z))];
  }

  // A single-channel volume holding a copy of channel `index` (throws ParameterError if absent).
  Volume extractChannel(int index) const;

  // Bytes the loaded float channels occupy, and the bytes the file's voxel type would take.
  uint64_t memoryBytes() const;
  uint64_t storedBytes() const;

  // Header fields worth showing (description, modality, ImageJ fields...), by name.
  std::map<std::string, std::string> metadata;

 private:
  Grid grid_;
  VoxelType storedType_ = VoxelType::F32;
  std::vector<ZeroedFloats> channels_;
};

}  // namespace fathom
