#pragma once
// Legacy VTK files holding STRUCTURED_POINTS: ASCII or BINARY (big-endian, as VTK writes it);
// DIMENSIONS, SPACING (or the old ASPECT_RATIO), ORIGIN; the first point-data array
// (SCALARS with its type and optional component count, LOOKUP_TABLE skipped; VECTORS and
// COLOR_SCALARS as channels).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "fathom/volume/Volume.h"

namespace fathom {

struct VtkLegacyHeader {
  bool binary = false;
  std::string title;
  Index3 dims{0, 0, 0};
  Vec3 spacing{1, 1, 1};
  Vec3 origin{0, 0, 0};
  VoxelType type = VoxelType::F32;
  int components = 1;
  std::string arrayName;
  bool colorScalars = false;  // COLOR_SCALARS: unsigned char in binary, floats in [0, 1] in ASCII
  size_t dataOffset = 0;      // first byte of the values
};

// Parses the header from the start of `bytes` (up to the first array's values).
VtkLegacyHeader parseVtkLegacyHeader(std::span<const uint8_t> bytes, const std::string& file);

Volume decodeVtkLegacy(std::span<const uint8_t> bytes, const std::string& file);
Volume readVtkLegacy(const std::filesystem::path& path);

}  // namespace fathom
