#pragma once
// MetaImage (ITK/VTK .mha with the data inside, .mhd with ElementDataFile naming a file, a LIST of
// slice files or a printf pattern); raw or zlib-compressed (CompressedData = True, .zraw);
// interleaved channels (ElementNumberOfChannels); TransformMatrix and Offset as orientation.
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fathom/volume/Volume.h"

namespace fathom {

struct MetaImageHeader {
  int dimensions = 0;
  std::vector<int64_t> sizes;
  VoxelType type = VoxelType::U8;
  int channels = 1;
  std::vector<double> spacing;
  std::vector<double> offset;
  std::vector<double> transform;  // NDims × NDims, one index axis after another
  bool bigEndian = false;
  bool compressed = false;
  int64_t compressedSize = -1;
  int64_t headerSize = 0;  // bytes to skip in each data file; -1: the data ends the file
  std::string dataFile;    // "LOCAL" or a file name; empty with a LIST/pattern
  std::vector<std::string> dataFiles;
  size_t headerBytes = 0;  // where LOCAL data starts
  std::map<std::string, std::string> fields;
};

// Parses the text header up to and including the ElementDataFile line (and a LIST after it).
MetaImageHeader parseMetaImageHeader(std::string_view text, const std::string& file);

// Decodes a .mha (ElementDataFile = LOCAL) held in memory.
Volume decodeMetaImage(std::span<const uint8_t> bytes, const std::string& file);

Volume readMetaImage(const std::filesystem::path& path);

}  // namespace fathom
