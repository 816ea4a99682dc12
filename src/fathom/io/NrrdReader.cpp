#include "fathom/io/NrrdReader.h"

#include <cmath>
#include <limits>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/io/Compression.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/TextValues.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {
namespace {

constexpr int kMaxDimension = 16;

VoxelType nrrdType(std::string_view name, const std::string& file) {
  std::string type = toLower(trim(name));
  if (type == "signed char" || type == "int8" || type == "int8_t") return VoxelType::I8;
  if (type == "uchar" || type == "unsigned char" || type == "uint8" || type == "uint8_t") return VoxelType::U8;
  if (type == "short" || type == "short int" || type == "signed short" || type == "signed short int" ||
      type == "int16" || type == "int16_t")
    return VoxelType::I16;
  if (type == "ushort" || type == "unsigned short" || type == "unsigned short int" || type == "uint16" ||
      type == "uint16_t")
    return VoxelType::U16;
  if (type == "int" || type == "signed int" || type == "int32" || type == "int32_t") return VoxelType::I32;
  if (type == "uint" || type == "unsigned int" || type == "uint32" || type == "uint32_t") return VoxelType::U32;
  if (type == "float") return VoxelType::F32;
  if (type == "double") return VoxelType::F64;
  if (type == "longlong" || type == "long long" || type == "long long int" || type == "signed long long" ||
      type == "signed long long int" || type == "int64" || type == "int64_t" || type == "ulonglong" ||
      type == "unsigned long long" || type == "unsigned long long int" || type == "uint64" || type == "uint64_t")
    throw UnsupportedError(file + ": 64-bit integer NRRD data is not supported");
  if (type == "block") throw UnsupportedError(file + ": NRRD 'block' data is not supported");
  throw UnsupportedError(file + ": unknown NRRD type '" + std::string(trim(name)) + "'");
}

std::string nrrdEncoding(std::string_view name, const std::string& file) {
  std::string encoding = toLower(trim(name));
  if (encoding == "raw") return "raw";
  if (encoding == "txt" || encoding == "text" || encoding == "ascii") return "ascii";
  if (encoding == "hex") return "hex";
  if (encoding == "gz" || encoding == "gzip") return "gzip";
  if (encoding == "bz2" || encoding == "bzip2") return "bzip2";
  throw UnsupportedError(file + ": unsupported NRRD encoding '" + std::string(trim(name)) + "'");
}

// "(1,0,0) (0,1,0) none" → vectors, with "none" as empty.
std::vector<std::optional<std::array<double, 3>>> parseVectors(std::string_view text, const std::string& context) {
  std::vector<std::optional<std::array<double, 3>>> vectors;
  size_t position = 0;
  while (position < text.size()) {
    while (position < text.size() && std::isspace(static_cast<unsigned char>(text[position]))) ++position;
    if (position >= text.size()) break;
    if (text.compare(position, 4, "none") == 0) {
      vectors.emplace_back();
      position += 4;
      continue;
    }
    if (text[position] != '(') throw InputError(context + ": expected '(' or 'none' in '" + std::string(text) + "'");
    size_t close = text.find(')', position);
    if (close == std::string_view::npos) throw InputError(context + ": missing ')' in '" + std::string(text) + "'");
    std::string inner(text.substr(position + 1, close - position - 1));
    for (char& c : inner)
      if (c == ',') c = ' ';
    std::vector<double> values = parseDoubles(inner, context);
    if (values.empty() || values.size() > 3)
      throw InputError(context + ": vectors must have 1 to 3 components, got " + std::to_string(values.size()));
    std::array<double, 3> vector{0, 0, 0};
    for (size_t index = 0; index < values.size(); ++index) vector[index] = values[index];
    vectors.emplace_back(vector);
    position = close + 1;
  }
  return vectors;
}

// "\"mm\" \"mm\" \"mm\"" → {"mm", "mm", "mm"}; also accepts unquoted words.
std::vector<std::string> parseQuotedStrings(std::string_view text) {
  std::vector<std::string> strings;
  size_t position = 0;
  while (position < text.size()) {
    while (position < text.size() && std::isspace(static_cast<unsigned char>(text[position]))) ++position;
    if (position >= text.size()) break;
    if (text[position] == '"') {
      size_t close = text.find('"', position + 1);
      if (close == std::string_view::npos) close = text.size();
      strings.emplace_back(text.substr(position + 1, close - position - 1));
      position = close + 1;
    } else {
      size_t end = position;
      while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
      strings.emplace_back(text.substr(position, end - position));
      position = end;
    }
  }
  return strings;
}

void requireAxisCount(size_t count, const NrrdHeader& header, const std::string& field, const std::string& file) {
  if (header.dimension == 0) throw InputError(file + ": NRRD field '" + field + "' comes before 'dimension'");
  if (count != size_t(header.dimension))
    throw InputError(file + ": NRRD field '" + field + "' has " + std::to_string(count) + " values, expected " +
                     std::to_string(header.dimension));
}

struct AxisLayout {
  int leadingChannels = 1;   // interleaved, fastest
  int trailingChannels = 1;  // planar, slowest
  std::vector<int> spatialAxes;
};

bool isSpatialKind(const std::string& kind) {
  std::string lower = toLower(kind);
  return lower == "domain" || lower == "space" || lower == "???" || lower == "none" || lower.empty();
}

AxisLayout axisLayout(const NrrdHeader& header, const std::string& file) {
  int dimension = header.dimension;
  std::vector<bool> spatial(size_t(dimension), true);
  if (!header.directions.empty()) {
    for (int axis = 0; axis < dimension; ++axis) spatial[size_t(axis)] = header.directions[size_t(axis)].has_value();
  } else if (!header.kinds.empty()) {
    for (int axis = 0; axis < dimension; ++axis) spatial[size_t(axis)] = isSpatialKind(header.kinds[size_t(axis)]);
  } else if (dimension == 4) {
    spatial[0] = false;  // teem's convention: components first
  }
  AxisLayout layout;
  int axis = 0;
  int64_t leading = 1, trailing = 1;
  for (; axis < dimension && !spatial[size_t(axis)]; ++axis) leading *= header.sizes[size_t(axis)];
  for (; axis < dimension && spatial[size_t(axis)] && layout.spatialAxes.size() < 3; ++axis)
    layout.spatialAxes.push_back(axis);
  for (; axis < dimension; ++axis) trailing *= header.sizes[size_t(axis)];
  if (layout.spatialAxes.empty()) throw UnsupportedError(file + ": the NRRD has no spatial axes");
  for (int check = layout.spatialAxes.back() + 1; check < dimension; ++check)
    if (spatial[size_t(check)] && layout.spatialAxes.size() < 3)
      throw UnsupportedError(file + ": NRRD with a non-spatial axis between spatial axes is not supported");
  if (leading > 1 && trailing > 1)
    throw UnsupportedError(file + ": NRRD with both leading and trailing non-spatial axes is not supported");
  if (leading > 4096 || trailing > 4096)
    throw UnsupportedError(file + ": NRRD with more than 4096 channels is not supported");
  layout.leadingChannels = int(leading);
  layout.trailingChannels = int(trailing);
  return layout;
}

Grid gridOf(const NrrdHeader& header, const AxisLayout& layout) {
  Grid grid;
  Index3 dims{1, 1, 1};
  for (size_t index = 0; index < layout.spatialAxes.size(); ++index) {
    int axis = layout.spatialAxes[index];
    dims[int(index)] = header.sizes[size_t(axis)];
    double spacing = 1.0;
    if (!header.directions.empty() && header.directions[size_t(axis)]) {
      const auto& vector = *header.directions[size_t(axis)];
      double norm = std::sqrt(vector[0] * vector[0] + vector[1] * vector[1] + vector[2] * vector[2]);
      if (norm > 0 && std::isfinite(norm)) {
        spacing = norm;
        for (int row = 0; row < 3; ++row) grid.direction[size_t(row * 3) + index] = vector[size_t(row)] / norm;
      }
    } else if (!header.spacings.empty() && std::isfinite(header.spacings[size_t(axis)]) &&
               header.spacings[size_t(axis)] != 0) {
      // A negative spacing flips the axis; keep the magnitude as spacing and the sign as direction.
      spacing = std::abs(header.spacings[size_t(axis)]);
      if (header.spacings[size_t(axis)] < 0) grid.direction[index * 4] = -1;
    }
    grid.spacing[int(index)] = spacing;
    if (!header.spaceUnits.empty() && index < header.spaceUnits.size() && grid.unit.empty())
      grid.unit = normalizeUnit(header.spaceUnits[index]);
    if (!header.units.empty() && grid.unit.empty()) grid.unit = normalizeUnit(header.units[size_t(axis)]);
  }
  grid.dims = dims;
  if (header.spaceOrigin)
    for (int row = 0; row < 3; ++row) grid.origin[row] = (*header.spaceOrigin)[size_t(row)];
  return grid;
}

// One piece of data (the attached data, or one data file): skips, decodes and returns exactly
// `expected` bytes in the stored type (ascii values are converted to little-endian stored values).
std::vector<uint8_t> decodePiece(std::span<const uint8_t> bytes, const NrrdHeader& header, uint64_t expected,
                                 const std::string& file) {
  size_t position = 0;
  for (int64_t line = 0; line < header.lineSkip; ++line) {
    while (position < bytes.size() && bytes[position] != '\n') ++position;
    if (position >= bytes.size()) throw InputError(file + ": truncated: fewer lines than 'line skip' says");
    ++position;
  }
  auto data = bytes.subspan(position);
  const std::string& encoding = header.encoding;
  if (encoding == "raw") {
    data = data.subspan(size_t(rawPayloadOffset(0, data.size(), header.byteSkip, expected, file)));
    requirePayload(data.size(), expected, file);
    return {data.begin(), data.begin() + ptrdiff_t(expected)};
  }
  if (header.byteSkip < 0)
    throw InputError(file + ": 'byte skip: -1' is only allowed with raw encoding");
  if (encoding == "gzip" || encoding == "bzip2") {
    uint64_t total = uint64_t(header.byteSkip) + expected;
    std::vector<uint8_t> inflated = encoding == "gzip" ? inflateBytes(data, total, true, file)
                                                       : bunzip2Bytes(data, total, true, file);
    inflated.erase(inflated.begin(), inflated.begin() + ptrdiff_t(header.byteSkip));
    return inflated;
  }
  if (uint64_t(header.byteSkip) > data.size()) requirePayload(0, expected, file);
  data = data.subspan(size_t(header.byteSkip));
  if (encoding == "hex") return decodeHexText(data, expected, file);
  return decodeAsciiValues(data, header.type, expected / bytesPerVoxel(header.type), file);
}

// The volume the header describes, with its metadata, before any voxel is decoded.
Volume allocateFor(const NrrdHeader& header, const std::string& file) {
  AxisLayout layout = axisLayout(header, file);
  Volume volume = allocateVolume(gridOf(header, layout), layout.leadingChannels * layout.trailingChannels, header.type,
                                 file);
  volume.metadata["format"] = "NRRD";
  if (!header.space.empty()) {
    std::string space = toLower(header.space);
    volume.metadata["space"] = space == "ras" || space == "right-anterior-superior" ? "RAS"
                               : space == "lps" || space == "left-posterior-superior" ? "LPS"
                                                                                      : header.space;
  }
  for (const auto& [key, value] : header.fields)
    if (key == "content" || key == "modality" || key.rfind("kinds", 0) == 0) volume.metadata["nrrd." + key] = value;
  return volume;
}

Volume assemble(const NrrdHeader& header, std::span<const uint8_t> payload, const std::string& file) {
  Volume volume = allocateFor(header, file);
  const int trailingChannels = axisLayout(header, file).trailingChannels;
  bool bigEndian = header.encoding == "ascii" ? false : header.bigEndian;
  if (trailingChannels == 1) {
    decodeInterleaved(volume, payload, header.type, bigEndian);
  } else {
    uint64_t channelBytes = payload.size() / uint64_t(trailingChannels);
    for (int channel = 0; channel < trailingChannels; ++channel)
      decodeChannel(volume, channel, payload.subspan(size_t(channelBytes) * size_t(channel), size_t(channelBytes)),
                    header.type, bigEndian);
  }
  return volume;
}

// Raw data that can be decoded straight from its files, with no copy of the payload: the common
// case (no line skip, channels fastest or a single channel).
bool readsStraightFromFile(const NrrdHeader& header, const std::string& file) {
  return header.encoding == "raw" && header.lineSkip == 0 && axisLayout(header, file).trailingChannels == 1;
}

uint64_t expectedBytes(const NrrdHeader& header, const std::string& file) {
  uint64_t total = bytesPerVoxel(header.type);
  for (int64_t size : header.sizes) total = checkedProduct({total, uint64_t(size)}, file);
  return total;
}

}  // namespace

NrrdHeader parseNrrdHeader(std::string_view text, const std::string& file) {
  NrrdHeader header;
  size_t position = 0;
  std::string_view line;
  if (!nextLine(text, position, line) || line.size() < 7 || line.substr(0, 4) != "NRRD")
    throw InputError(file + ": not a NRRD file (no NRRD000x magic)");
  bool sawType = false, sawSizes = false, sawEncoding = false;
  while (true) {
    size_t lineStart = position;
    if (!nextLine(text, position, line)) {
      header.headerBytes = text.size();
      break;
    }
    if (trim(line).empty()) {
      header.headerBytes = position;
      break;
    }
    (void)lineStart;
    if (line.front() == '#') continue;
    size_t colon = line.find(':');
    if (colon == std::string_view::npos) throw InputError(file + ": NRRD header line without ':': '" + std::string(line.substr(0, 80)) + "'");
    bool keyValue = colon + 1 < line.size() && line[colon + 1] == '=';
    std::string key = toLower(trim(line.substr(0, colon)));
    std::string_view value = trim(line.substr(colon + (keyValue ? 2 : 1)));
    if (keyValue) {
      header.fields["kv." + key] = std::string(value);
      continue;
    }
    std::string context = file + ": NRRD field '" + key + "'";
    header.fields[key] = std::string(value);
    if (key == "dimension") {
      if (header.dimension != 0) throw InputError(context + " appears twice");
      int64_t dimension = parseInteger(value, context);
      if (dimension < 1 || dimension > kMaxDimension)
        throw InputError(context + " is " + std::to_string(dimension) + ", expected 1 to " + std::to_string(kMaxDimension));
      header.dimension = int(dimension);
    } else if (key == "type") {
      header.type = nrrdType(value, file);
      sawType = true;
    } else if (key == "sizes") {
      header.sizes = parseIntegers(value, context);
      requireAxisCount(header.sizes.size(), header, key, file);
      for (int64_t size : header.sizes)
        if (size < 1) throw InputError(context + ": sizes must be positive, got " + std::to_string(size));
      sawSizes = true;
    } else if (key == "spacings") {
      header.spacings.clear();
      for (const auto& word : splitWords(value))
        header.spacings.push_back(toLower(word) == "nan" ? std::numeric_limits<double>::quiet_NaN() : parseDouble(word, context));
      requireAxisCount(header.spacings.size(), header, key, file);
    } else if (key == "space directions") {
      header.directions = parseVectors(value, context);
      requireAxisCount(header.directions.size(), header, key, file);
    } else if (key == "space origin") {
      auto vectors = parseVectors(value, context);
      if (vectors.size() != 1 || !vectors[0]) throw InputError(context + ": expected one vector");
      header.spaceOrigin = vectors[0];
    } else if (key == "kinds") {
      header.kinds = splitWords(value);
      requireAxisCount(header.kinds.size(), header, key, file);
    } else if (key == "space units") {
      header.spaceUnits = parseQuotedStrings(value);
    } else if (key == "units") {
      header.units = parseQuotedStrings(value);
      requireAxisCount(header.units.size(), header, key, file);
    } else if (key == "space") {
      header.space = std::string(value);
    } else if (key == "endian") {
      std::string endian = toLower(value);
      if (endian != "big" && endian != "little") throw InputError(context + ": expected 'big' or 'little'");
      header.bigEndian = endian == "big";
    } else if (key == "encoding") {
      header.encoding = nrrdEncoding(value, file);
      sawEncoding = true;
    } else if (key == "line skip" || key == "lineskip") {
      header.lineSkip = parseInteger(value, context);
      if (header.lineSkip < 0) throw InputError(context + " must not be negative");
    } else if (key == "byte skip" || key == "byteskip") {
      header.byteSkip = parseInteger(value, context);
      if (header.byteSkip < -1) throw InputError(context + " must be -1 or more");
    } else if (key == "data file" || key == "datafile") {
      auto words = splitWords(value);
      if (words.empty()) throw InputError(context + " is empty");
      if (words[0] == "LIST") {
        if (words.size() > 1) header.dataFileDimension = parseInteger(words[1], context);
        // Every remaining line names one file.
        while (nextLine(text, position, line))
          if (!trim(line).empty()) header.dataFiles.emplace_back(trim(line));
        header.headerBytes = text.size();
        if (header.dataFiles.empty()) throw InputError(context + ": LIST names no files");
        break;
      }
      if (words.size() >= 4 && value.find('%') != std::string_view::npos) {
        header.dataFiles = expandFilePattern(words[0], parseInteger(words[1], context), parseInteger(words[2], context),
                                             parseInteger(words[3], context), context);
        if (words.size() > 4) header.dataFileDimension = parseInteger(words[4], context);
      } else {
        header.dataFiles = {std::string(value)};
      }
    }
  }
  if (header.dimension == 0) throw InputError(file + ": NRRD header has no 'dimension'");
  if (!sawType) throw InputError(file + ": NRRD header has no 'type'");
  if (!sawSizes) throw InputError(file + ": NRRD header has no 'sizes'");
  if (!sawEncoding) throw InputError(file + ": NRRD header has no 'encoding'");
  // Per-axis fields given before a repeated or late field must still have one value per axis.
  requireAxisCount(header.sizes.size(), header, "sizes", file);
  if (!header.spacings.empty()) requireAxisCount(header.spacings.size(), header, "spacings", file);
  if (!header.directions.empty()) requireAxisCount(header.directions.size(), header, "space directions", file);
  if (!header.kinds.empty()) requireAxisCount(header.kinds.size(), header, "kinds", file);
  if (!header.units.empty()) requireAxisCount(header.units.size(), header, "units", file);
  if (header.dataFileDimension < 0 || header.dataFileDimension > header.dimension)
    throw InputError(file + ": NRRD data file dimension " + std::to_string(header.dataFileDimension) + " is out of range");
  return header;
}

Volume decodeNrrd(std::span<const uint8_t> bytes, const std::string& file) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  NrrdHeader header = parseNrrdHeader(text, file);
  if (!header.dataFiles.empty()) throw InputError(file + ": detached NRRD header: its data is in another file");
  uint64_t expected = expectedBytes(header, file);
  axisLayout(header, file);  // reject unsupported layouts before decoding anything
  std::vector<uint8_t> payload = decodePiece(bytes.subspan(header.headerBytes), header, expected, file);
  return assemble(header, payload, file);
}

Volume readNrrd(const std::filesystem::path& path) {
  const std::string file = path.string();
  uint64_t size = fileSizeOf(path);
  // Headers are small; read enough to find the blank line (or all of a detached header).
  std::vector<uint8_t> head = readFilePrefix(path, size_t(std::min<uint64_t>(size, 1 << 20)));
  std::string_view text(reinterpret_cast<const char*>(head.data()), head.size());
  NrrdHeader header = parseNrrdHeader(text, file);
  uint64_t expected = expectedBytes(header, file);
  AxisLayout layout = axisLayout(header, file);
  (void)layout;
  checkAllocation(expected, file);
  if (header.dataFiles.empty()) {
    if (header.headerBytes >= head.size() && size > head.size())
      throw InputError(file + ": NRRD header longer than 1 MiB or without the blank line that ends it");
    if (readsStraightFromFile(header, file)) {
      Volume volume = allocateFor(header, file);
      const uint64_t offset = rawPayloadOffset(header.headerBytes, size, header.byteSkip, expected, file);
      decodeInterleavedFromFile(volume, {path, offset, header.type, header.bigEndian}, 0, volume.voxelCount());
      return volume;
    }
    std::vector<uint8_t> rest = readFileBytes(path, header.headerBytes);
    std::vector<uint8_t> payload = decodePiece(rest, header, expected, file);
    return assemble(header, payload, file);
  }
  size_t files = header.dataFiles.size();
  if (expected % files != 0)
    throw InputError(file + ": " + std::to_string(files) + " data files cannot split " + std::to_string(expected) +
                     " bytes evenly");
  if (header.dataFileDimension > 0) {
    uint64_t perFile = bytesPerVoxel(header.type);
    for (int64_t axis = 0; axis < header.dataFileDimension; ++axis) perFile *= uint64_t(header.sizes[size_t(axis)]);
    if (perFile * files != expected)
      throw InputError(file + ": " + std::to_string(files) + " data files of " + std::to_string(perFile) +
                       " bytes do not match the sizes");
  }
  uint64_t perFile = expected / files;
  if (readsStraightFromFile(header, file) &&
      perFile % (bytesPerVoxel(header.type) * uint64_t(axisLayout(header, file).leadingChannels)) == 0) {
    Volume volume = allocateFor(header, file);
    const int64_t voxelsPerFile = volume.voxelCount() / int64_t(files);
    for (size_t index = 0; index < files; ++index) {
      std::filesystem::path dataPath = dataFileOf(path, header.dataFiles[index]);
      const uint64_t offset = rawPayloadOffset(0, fileSizeOf(dataPath), header.byteSkip, perFile, dataPath.string());
      decodeInterleavedFromFile(volume, {dataPath, offset, header.type, header.bigEndian},
                                int64_t(index) * voxelsPerFile, voxelsPerFile);
    }
    return volume;
  }
  std::vector<uint8_t> payload;
  for (const auto& name : header.dataFiles) {
    std::filesystem::path dataPath = dataFileOf(path, name);
    std::vector<uint8_t> bytes = readFileBytes(dataPath);
    std::vector<uint8_t> piece = decodePiece(bytes, header, perFile, dataPath.string());
    payload.insert(payload.end(), piece.begin(), piece.end());
  }
  return assemble(header, payload, file);
}

}  // namespace fathom
