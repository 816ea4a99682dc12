#include "fathom/io/MetaImageReader.h"

#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/io/Compression.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {
namespace {

VoxelType metaType(std::string_view name, const std::string& file) {
  std::string type(trim(name));
  if (type.size() > 6 && type.substr(type.size() - 6) == "_ARRAY") type.resize(type.size() - 6);
  if (type == "MET_UCHAR") return VoxelType::U8;
  if (type == "MET_CHAR") return VoxelType::I8;
  if (type == "MET_USHORT") return VoxelType::U16;
  if (type == "MET_SHORT") return VoxelType::I16;
  if (type == "MET_UINT" || type == "MET_ULONG") return VoxelType::U32;  // MetaIO's LONG is 4 bytes
  if (type == "MET_INT" || type == "MET_LONG") return VoxelType::I32;
  if (type == "MET_FLOAT") return VoxelType::F32;
  if (type == "MET_DOUBLE") return VoxelType::F64;
  if (type == "MET_LONG_LONG" || type == "MET_ULONG_LONG")
    throw UnsupportedError(file + ": 64-bit integer MetaImage data is not supported");
  throw UnsupportedError(file + ": unknown MetaImage ElementType '" + type + "'");
}

bool parseBool(std::string_view value) {
  std::string lower = toLower(trim(value));
  return lower == "true" || lower == "1" || lower == "yes";
}

// A fourth axis (time) becomes planar channels: how many volumes the file holds.
int64_t framesOf(const MetaImageHeader& header, const std::string& file) {
  int64_t frames = 1;
  for (int axis = 3; axis < header.dimensions; ++axis) frames *= header.sizes[size_t(axis)];
  if (frames > 1 && header.channels > 1)
    throw UnsupportedError(file + ": MetaImage with both channels and a fourth axis is not supported");
  if (frames > 4096) throw UnsupportedError(file + ": MetaImage with more than 4096 volumes is not supported");
  return frames;
}

// The volume the header describes, with its metadata, before any voxel is decoded.
Volume allocateFor(const MetaImageHeader& header, const std::string& file) {
  Grid grid;
  Index3 dims{1, 1, 1};
  int spatial = std::min(header.dimensions, 3);
  for (int axis = 0; axis < spatial; ++axis) {
    dims[axis] = header.sizes[size_t(axis)];
    if (size_t(axis) < header.spacing.size() && std::isfinite(header.spacing[size_t(axis)]) &&
        header.spacing[size_t(axis)] > 0)
      grid.spacing[axis] = header.spacing[size_t(axis)];
    if (size_t(axis) < header.offset.size() && std::isfinite(header.offset[size_t(axis)]))
      grid.origin[axis] = header.offset[size_t(axis)];
  }
  int n = header.dimensions;
  if (header.transform.size() == size_t(n) * size_t(n) && n >= 2) {
    bool finite = true;
    for (double value : header.transform) finite = finite && std::isfinite(value);
    if (finite)
      for (int axis = 0; axis < spatial; ++axis)
        for (int row = 0; row < spatial; ++row)
          grid.direction[size_t(row * 3 + axis)] = header.transform[size_t(axis * n + row)];
  }
  grid.dims = dims;
  Volume volume = allocateVolume(grid, header.channels * int(framesOf(header, file)), header.type, file);
  volume.metadata["format"] = "MetaImage";
  for (const char* key : {"AnatomicalOrientation", "Modality", "ElementDataFile"})
    if (auto it = header.fields.find(key); it != header.fields.end()) volume.metadata[std::string("metaimage.") + key] = it->second;
  return volume;
}

Volume assemble(const MetaImageHeader& header, std::span<const uint8_t> payload, const std::string& file) {
  Volume volume = allocateFor(header, file);
  const int64_t frames = framesOf(header, file);
  if (frames == 1) {
    decodeInterleaved(volume, payload, header.type, header.bigEndian);
  } else {
    uint64_t frameBytes = payload.size() / uint64_t(frames);
    for (int frame = 0; frame < frames; ++frame)
      decodeChannel(volume, frame, payload.subspan(size_t(frameBytes) * size_t(frame), size_t(frameBytes)), header.type,
                    header.bigEndian);
  }
  return volume;
}

uint64_t expectedBytes(const MetaImageHeader& header, const std::string& file) {
  uint64_t total = checkedProduct({bytesPerVoxel(header.type), uint64_t(header.channels)}, file);
  for (int64_t size : header.sizes) total = checkedProduct({total, uint64_t(size)}, file);
  return total;
}

// HeaderSize as a skip: -1 (the data is the file's last bytes), or bytes to skip (none when absent).
int64_t dataSkip(const MetaImageHeader& header) { return header.headerSize == -1 ? -1 : std::max<int64_t>(0, header.headerSize); }

// One data block: skip HeaderSize, inflate when compressed, return exactly `expected` bytes.
std::vector<uint8_t> decodeBlock(std::span<const uint8_t> bytes, const MetaImageHeader& header, uint64_t expected,
                                 const std::string& file) {
  if (header.compressed) {
    std::span<const uint8_t> data = bytes;
    if (header.headerSize > 0) {
      if (uint64_t(header.headerSize) > data.size()) requirePayload(0, expected, file);
      data = data.subspan(size_t(header.headerSize));
    }
    return inflateBytes(data, expected, true, file);
  }
  std::span<const uint8_t> data = bytes.subspan(size_t(rawPayloadOffset(0, bytes.size(), dataSkip(header), expected, file)));
  requirePayload(data.size(), expected, file);
  return {data.begin(), data.begin() + ptrdiff_t(expected)};
}

}  // namespace

MetaImageHeader parseMetaImageHeader(std::string_view text, const std::string& file) {
  MetaImageHeader header;
  size_t position = 0;
  std::string_view line;
  bool sawData = false, sawType = false;
  while (nextLine(text, position, line)) {
    if (trim(line).empty() || trim(line).front() == '#') continue;
    size_t equals = line.find('=');
    if (equals == std::string_view::npos) {
      if (header.fields.empty()) throw InputError(file + ": not a MetaImage header (no 'Key = Value' line)");
      throw InputError(file + ": MetaImage header line without '=': '" + std::string(line.substr(0, 80)) + "'");
    }
    std::string key(trim(line.substr(0, equals)));
    std::string_view value = trim(line.substr(equals + 1));
    header.fields[key] = std::string(value);
    std::string context = file + ": MetaImage field '" + key + "'";
    std::string lower = toLower(key);
    if (lower == "ndims") {
      int64_t dimensions = parseInteger(value, context);
      if (dimensions < 1 || dimensions > 4)
        throw UnsupportedError(context + " is " + std::to_string(dimensions) + ", expected 1 to 4");
      header.dimensions = int(dimensions);
    } else if (lower == "dimsize") {
      header.sizes = parseIntegers(value, context);
      for (int64_t size : header.sizes)
        if (size < 1) throw InputError(context + ": sizes must be positive, got " + std::to_string(size));
    } else if (lower == "elementtype") {
      header.type = metaType(value, file);
      sawType = true;
    } else if (lower == "elementnumberofchannels") {
      int64_t channels = parseInteger(value, context);
      if (channels < 1 || channels > 4096) throw InputError(context + " must be 1 to 4096");
      header.channels = int(channels);
    } else if (lower == "elementspacing") {
      header.spacing = parseDoubles(value, context);
    } else if (lower == "elementsize") {
      if (header.spacing.empty()) header.spacing = parseDoubles(value, context);
    } else if (lower == "offset" || lower == "position" || lower == "origin") {
      header.offset = parseDoubles(value, context);
    } else if (lower == "transformmatrix" || lower == "rotation" || lower == "orientation") {
      header.transform = parseDoubles(value, context);
    } else if (lower == "elementbyteordermsb" || lower == "binarydatabyteordermsb") {
      header.bigEndian = parseBool(value);
    } else if (lower == "compresseddata") {
      header.compressed = parseBool(value);
    } else if (lower == "compresseddatasize") {
      header.compressedSize = parseInteger(value, context);
    } else if (lower == "headersize") {
      header.headerSize = parseInteger(value, context);
      if (header.headerSize < -1) throw InputError(context + " must be -1 or more");
    } else if (lower == "elementdatafile") {
      sawData = true;
      auto words = splitWords(value);
      if (words.empty()) throw InputError(context + " is empty");
      if (words[0] == "LIST") {
        while (nextLine(text, position, line))
          if (!trim(line).empty()) header.dataFiles.emplace_back(trim(line));
        if (header.dataFiles.empty()) throw InputError(context + ": LIST names no files");
      } else if (words.size() >= 4 && value.find('%') != std::string_view::npos) {
        header.dataFiles = expandFilePattern(words[0], parseInteger(words[1], context), parseInteger(words[2], context),
                                             parseInteger(words[3], context), context);
      } else {
        header.dataFile = std::string(value);
      }
      header.headerBytes = position;
      break;  // ElementDataFile ends the header
    }
  }
  if (!sawData) throw InputError(file + ": MetaImage header has no ElementDataFile");
  if (header.dimensions == 0) throw InputError(file + ": MetaImage header has no NDims");
  if (header.sizes.size() != size_t(header.dimensions))
    throw InputError(file + ": MetaImage DimSize has " + std::to_string(header.sizes.size()) + " values, NDims is " +
                     std::to_string(header.dimensions));
  if (!sawType) throw InputError(file + ": MetaImage header has no ElementType");
  return header;
}

Volume decodeMetaImage(std::span<const uint8_t> bytes, const std::string& file) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  MetaImageHeader header = parseMetaImageHeader(text, file);
  if (header.dataFile != "LOCAL") throw InputError(file + ": the MetaImage data is in another file");
  uint64_t expected = expectedBytes(header, file);
  MetaImageHeader local = header;
  local.headerSize = 0;  // HeaderSize applies to separate data files
  return assemble(header, decodeBlock(bytes.subspan(header.headerBytes), local, expected, file), file);
}

Volume readMetaImage(const std::filesystem::path& path) {
  const std::string file = path.string();
  uint64_t size = fileSizeOf(path);
  std::vector<uint8_t> head = readFilePrefix(path, size_t(std::min<uint64_t>(size, 1 << 20)));
  std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
  MetaImageHeader header = parseMetaImageHeader(text, file);
  uint64_t expected = expectedBytes(header, file);
  checkAllocation(expected, file);
  // Uncompressed voxels of one volume are decoded straight from the file, without a copy.
  const bool straight = !header.compressed && framesOf(header, file) == 1;
  if (header.dataFile == "LOCAL") {
    if (straight) {
      Volume volume = allocateFor(header, file);
      const uint64_t offset = rawPayloadOffset(header.headerBytes, size, dataSkip(header), expected, file);
      decodeInterleavedFromFile(volume, {path, offset, header.type, header.bigEndian}, 0, volume.voxelCount());
      return volume;
    }
    std::vector<uint8_t> rest = readFileBytes(path, header.headerBytes);
    MetaImageHeader local = header;
    local.headerSize = 0;
    return assemble(header, decodeBlock(rest, local, expected, file), file);
  }
  std::vector<std::string> names = header.dataFiles.empty() ? std::vector<std::string>{header.dataFile} : header.dataFiles;
  if (expected % names.size() != 0)
    throw InputError(file + ": " + std::to_string(names.size()) + " data files cannot split the data evenly");
  uint64_t perFile = expected / names.size();
  const uint64_t voxelBytes = bytesPerVoxel(header.type) * uint64_t(header.channels);
  if (straight && perFile % voxelBytes == 0) {
    Volume volume = allocateFor(header, file);
    const int64_t voxelsPerFile = int64_t(perFile / voxelBytes);
    for (size_t index = 0; index < names.size(); ++index) {
      std::filesystem::path dataPath = dataFileOf(path, names[index]);
      const uint64_t offset = rawPayloadOffset(0, fileSizeOf(dataPath), dataSkip(header), perFile, dataPath.string());
      decodeInterleavedFromFile(volume, {dataPath, offset, header.type, header.bigEndian},
                                int64_t(index) * voxelsPerFile, voxelsPerFile);
    }
    return volume;
  }
  std::vector<uint8_t> payload;
  for (const auto& name : names) {
    std::filesystem::path dataPath = dataFileOf(path, name);
    std::vector<uint8_t> bytes;
    if (!header.compressed && header.headerSize >= 0) {
      uint64_t dataSize = fileSizeOf(dataPath);
      if (uint64_t(header.headerSize) > dataSize) requirePayload(0, perFile, dataPath.string());
      requirePayload(dataSize - uint64_t(header.headerSize), perFile, dataPath.string());
      bytes = readFileBytes(dataPath, uint64_t(header.headerSize), perFile);
    } else {
      bytes = decodeBlock(readFileBytes(dataPath), header, perFile, dataPath.string());
    }
    payload.insert(payload.end(), bytes.begin(), bytes.end());
  }
  return assemble(header, payload, file);
}

}  // namespace fathom
