#pragma once
// Turning a block of stored voxels into the float channels of a Volume, shared by every reader.
#include <cstdint>
#include <filesystem>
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

// Raw stored voxels in a file, from byte `offset` on (NRRD, MetaImage, NIfTI, raw).
struct RawPayload {
  std::filesystem::path path;
  uint64_t offset = 0;
  VoxelType type = VoxelType::U8;
  bool bigEndian = false;
};

// Where `expected` bytes of raw voxels start in a file of `size` bytes whose data begins at
// `dataStart`: `skip` bytes further on, or, for a skip of -1, at the end of the file (NRRD's byte
// skip, MetaImage's HeaderSize). InputError naming `file` when they cannot all be there.
uint64_t rawPayloadOffset(uint64_t dataStart, uint64_t size, int64_t skip, uint64_t expected, const std::string& file);

// decodeInterleaved and decodeChannel, read straight from the file: `voxels` voxels (of all
// channels, or of `channel`) into the volume from voxel `firstVoxel` on. Pieces of 1 MiB are read
// and decoded in parallel, so the payload is never held whole and the volume's pages are first
// touched by every thread. A file shorter than that is an InputError naming it.
void decodeInterleavedFromFile(Volume& volume, const RawPayload& payload, int64_t firstVoxel, int64_t voxels);
void decodeChannelFromFile(Volume& volume, int channel, const RawPayload& payload, int64_t firstVoxel,
                           int64_t voxels);

// Multiplies by `slope` and adds `intercept` in every channel.
void applyRescale(Volume& volume, double slope, double intercept);

}  // namespace fathom
