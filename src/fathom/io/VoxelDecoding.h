#pragma once
// Turning a block of stored voxels into the float channels of a Volume, shared by every reader.
#include <cstdint>
#include <span>
#include <string>

#include "fathom/volume/Volume.h"

namespace fathom {

// A Volume allocated for `grid` × `channels`, with size overflow and available memory checked
// first; errors name `file`.
Volume allocateVolume(const Grid& grid, int channels, VoxelType storedType, const std::string& file);

// Bytes that `voxels` × `channels` stored values take, overflow-checked (InputError naming file).
uint64_t payloadBytes(Index3 dims, int channels, VoxelType type, const std::string& file);

// Throws InputError "<file>: truncated ..." when `available` < `expected` bytes.
void requirePayload(uint64_t available, uint64_t expected, const std::string& file);

// `bytes` hold voxelCount × channels values, channels fastest (NRRD, MetaImage, VTK, RGB TIFF);
// decodes into the volume's channels starting at voxel `firstVoxel`.
void decodeInterleaved(Volume& volume, std::span<const uint8_t> bytes, VoxelType type, bool bigEndian,
                       int64_t firstVoxel = 0);

// `bytes` hold `count` values of one channel, written from voxel `firstVoxel` on.
void decodeChannel(Volume& volume, int channel, std::span<const uint8_t> bytes, VoxelType type, bool bigEndian,
                   int64_t firstVoxel = 0);

// Multiplies by `slope` and adds `intercept` in every channel.
void applyRescale(Volume& volume, double slope, double intercept);

}  // namespace fathom
