#pragma once
// Voxel values written as text (NRRD ascii/hex, VTK ASCII, VTI ascii), converted to the stored
// type in host byte order so they decode like binary data.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fathom/volume/VoxelType.h"

namespace fathom {

// Reads `count` white-space (or comma) separated numbers; InputError when there are fewer or one
// does not parse. Values outside an integer type's range are clamped.
std::vector<uint8_t> decodeAsciiValues(std::span<const uint8_t> text, VoxelType type, uint64_t count,
                                       const std::string& file);

// Two hex digits per byte, white space ignored; exactly `bytes` bytes.
std::vector<uint8_t> decodeHexText(std::span<const uint8_t> text, uint64_t bytes, const std::string& file);

}  // namespace fathom
