#pragma once
// NRRD (teem's "nearly raw raster data"): attached .nrrd and detached .nhdr headers; raw, ascii,
// hex, gzip and bzip2 encodings; spacings or space directions; one data file, a LIST, or a printf
// pattern of slice files; line skip and byte skip; a leading non-spatial axis as channels.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

struct NrrdHeader {
  int dimension = 0;
  VoxelType type = VoxelType::U8;
  std::vector<int64_t> sizes;
  std::vector<double> spacings;                                   // NaN where unknown
  std::vector<std::optional<std::array<double, 3>>> directions;   // "none" = empty
  std::optional<std::array<double, 3>> spaceOrigin;
  std::vector<std::string> kinds;
  std::vector<std::string> spaceUnits;
  std::vector<std::string> units;
  std::string space;
  std::string encoding = "raw";  // raw, ascii, hex, gzip, bzip2
  bool bigEndian = false;
  std::vector<std::string> dataFiles;  // empty: data follows the header in the same file
  int64_t dataFileDimension = 0;       // axes each data file holds (0 = dimension - 1)
  int64_t lineSkip = 0;
  int64_t byteSkip = 0;
  size_t headerBytes = 0;  // bytes up to and including the blank line that ends the header
  std::map<std::string, std::string> fields;  // every field as written, for metadata
};

// Parses a NRRD header from the start of `text` (through the blank line or the end of the text).
// Throws InputError/UnsupportedError naming `file`.
NrrdHeader parseNrrdHeader(std::string_view text, const std::string& file);

// Decodes an attached NRRD held in memory (header and data).
Volume decodeNrrd(std::span<const uint8_t> bytes, const std::string& file);

Volume readNrrd(const std::filesystem::path& path);

}  // namespace fathom
