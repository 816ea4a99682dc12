#include "fathom/io/VtiReader.h"

#include <pugixml.hpp>

#include <cmath>
#include <cstring>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/io/Compression.h"
#include "fathom/io/Endian.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/TextValues.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {
namespace {

VoxelType vtiType(const std::string& name, const std::string& file) {
  if (name == "UInt8") return VoxelType::U8;
  if (name == "Int8") return VoxelType::I8;
  if (name == "UInt16") return VoxelType::U16;
  if (name == "Int16") return VoxelType::I16;
  if (name == "UInt32") return VoxelType::U32;
  if (name == "Int32") return VoxelType::I32;
  if (name == "Float32") return VoxelType::F32;
  if (name == "Float64") return VoxelType::F64;
  throw UnsupportedError(file + ": VTK XML data type '" + name + "' is not supported");
}

struct Extent {
  int64_t lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0};
  Index3 size() const { return {upper[0] - lower[0] + 1, upper[1] - lower[1] + 1, upper[2] - lower[2] + 1}; }
};

Extent parseExtent(const char* text, const std::string& file) {
  std::vector<int64_t> values = parseIntegers(text ? text : "", file + ": VTK XML Extent");
  if (values.size() != 6) throw InputError(file + ": VTK XML extent needs six integers");
  Extent extent;
  for (int axis = 0; axis < 3; ++axis) {
    extent.lower[axis] = values[size_t(2 * axis)];
    extent.upper[axis] = values[size_t(2 * axis + 1)];
    if (extent.upper[axis] < extent.lower[axis] || extent.upper[axis] - extent.lower[axis] > (int64_t(1) << 31))
      throw InputError(file + ": VTK XML extent is empty or absurd");
  }
  return extent;
}

struct Encoding {
  bool bigEndian = false;
  size_t headerBytes = 4;  // UInt32 or UInt64
  bool compressed = false;
};

uint64_t headerValue(std::span<const uint8_t> bytes, size_t index, const Encoding& encoding, const std::string& file) {
  size_t offset = index * encoding.headerBytes;
  if (offset + encoding.headerBytes > bytes.size()) throw InputError(file + ": truncated VTK XML data header");
  bool swap = encoding.bigEndian != hostIsBigEndian();
  return encoding.headerBytes == 8 ? loadValue<uint64_t>(bytes.data() + offset, swap)
                                   : loadValue<uint32_t>(bytes.data() + offset, swap);
}

// A binary block (already base64-decoded, or raw appended bytes): header then data; returns exactly
// `expected` uncompressed bytes.
std::vector<uint8_t> decodeBinaryBlock(std::span<const uint8_t> bytes, const Encoding& encoding, uint64_t expected,
                                       const std::string& file) {
  if (!encoding.compressed) {
    uint64_t size = headerValue(bytes, 0, encoding, file);
    if (size < expected) requirePayload(size, expected, file);
    auto data = bytes.subspan(encoding.headerBytes);
    requirePayload(data.size(), expected, file);
    return {data.begin(), data.begin() + ptrdiff_t(expected)};
  }
  uint64_t blocks = headerValue(bytes, 0, encoding, file);
  uint64_t blockSize = headerValue(bytes, 1, encoding, file);
  uint64_t lastSize = headerValue(bytes, 2, encoding, file);
  if (blocks == 0 && expected == 0) return {};
  if (blocks == 0 || blockSize == 0 || blocks > bytes.size() / encoding.headerBytes)
    throw InputError(file + ": invalid VTK XML compression header");
  uint64_t total = (blocks - 1) * blockSize + (lastSize ? lastSize : blockSize);
  if ((blocks - 1) > expected / blockSize || total != expected)
    throw InputError(file + ": VTK XML compressed size " + std::to_string(total) + " does not match the extent (" +
                     std::to_string(expected) + " bytes)");
  size_t position = (3 + size_t(blocks)) * encoding.headerBytes;
  if (position > bytes.size()) throw InputError(file + ": truncated VTK XML compression header");
  checkAllocation(expected, file);
  std::vector<uint8_t> output;
  for (uint64_t block = 0; block < blocks; ++block) {
    uint64_t compressedSize = headerValue(bytes, 3 + size_t(block), encoding, file);
    if (compressedSize > bytes.size() - position) throw InputError(file + ": truncated: VTK XML compressed block " + std::to_string(block));
    uint64_t size = block + 1 == blocks && lastSize ? lastSize : blockSize;
    std::vector<uint8_t> piece = inflateBytes(bytes.subspan(position, size_t(compressedSize)), size, true, file);
    output.insert(output.end(), piece.begin(), piece.end());
    position += size_t(compressedSize);
  }
  return output;
}

}  // namespace

std::vector<uint8_t> decodeBase64(std::string_view text, const std::string& file, uint64_t maxBytes) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    if (c == '=') return -2;
    return -1;
  };
  std::vector<uint8_t> output;
  output.reserve(std::min<uint64_t>(text.size() / 4 * 3 + 3, maxBytes));
  int group[4];
  int count = 0;
  for (char c : text) {
    if (output.size() >= maxBytes) break;
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    int v = value(c);
    if (v == -1) throw InputError(file + ": invalid character in base64 data");
    group[count++] = v;
    if (count < 4) continue;
    count = 0;
    if (group[0] < 0 || group[1] < 0) throw InputError(file + ": invalid base64 padding");
    output.push_back(uint8_t((group[0] << 2) | (group[1] >> 4)));
    if (group[2] >= 0) {
      output.push_back(uint8_t(((group[1] & 15) << 4) | (group[2] >> 2)));
      if (group[3] >= 0) output.push_back(uint8_t(((group[2] & 3) << 6) | group[3]));
    }
  }
  if (output.size() > maxBytes) output.resize(size_t(maxBytes));
  return output;
}

Volume decodeVti(std::span<const uint8_t> bytes, const std::string& file) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  // Appended raw data is not XML: parse the document up to it, and keep the bytes aside.
  std::string_view appended;
  bool appendedRaw = false;
  std::string xml;
  size_t appendedTag = text.find("<AppendedData");
  if (appendedTag != std::string_view::npos) {
    size_t tagEnd = text.find('>', appendedTag);
    size_t underscore = tagEnd == std::string_view::npos ? tagEnd : text.find('_', tagEnd);
    if (underscore == std::string_view::npos) throw InputError(file + ": malformed VTK XML AppendedData");
    std::string_view tag = text.substr(appendedTag, tagEnd - appendedTag);
    appendedRaw = tag.find("\"raw\"") != std::string_view::npos;
    appended = text.substr(underscore + 1);
    size_t close = appended.rfind("</AppendedData>");
    if (close != std::string_view::npos) appended = appended.substr(0, close);
    xml = std::string(text.substr(0, appendedTag)) + "</VTKFile>";
  } else {
    xml = std::string(text);
  }
  pugi::xml_document document;
  pugi::xml_parse_result parsed = document.load_buffer(xml.data(), xml.size());
  if (!parsed) throw InputError(file + ": not valid VTK XML (" + std::string(parsed.description()) + ")");
  pugi::xml_node root = document.child("VTKFile");
  if (!root) throw InputError(file + ": not a VTK XML file (no VTKFile element)");
  if (std::string(root.attribute("type").as_string()) != "ImageData")
    throw UnsupportedError(file + ": VTK XML type '" + std::string(root.attribute("type").as_string()) +
                           "' is not supported (only ImageData)");
  Encoding encoding;
  encoding.bigEndian = std::string(root.attribute("byte_order").as_string("LittleEndian")) == "BigEndian";
  std::string headerType = root.attribute("header_type").as_string("UInt32");
  if (headerType == "UInt64") encoding.headerBytes = 8;
  else if (headerType != "UInt32") throw UnsupportedError(file + ": VTK XML header_type " + headerType + " is not supported");
  std::string compressor = root.attribute("compressor").as_string("");
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    throw UnsupportedError(file + ": VTK XML compressor " + compressor + " is not supported (only vtkZLibDataCompressor)");
  encoding.compressed = !compressor.empty();

  pugi::xml_node image = root.child("ImageData");
  if (!image) throw InputError(file + ": VTK XML file has no ImageData element");
  Extent whole = parseExtent(image.attribute("WholeExtent").as_string(), file);
  std::vector<double> spacing = parseDoubles(image.attribute("Spacing").as_string("1 1 1"), file + ": VTK XML Spacing");
  std::vector<double> origin = parseDoubles(image.attribute("Origin").as_string("0 0 0"), file + ": VTK XML Origin");
  std::vector<double> direction = parseDoubles(image.attribute("Direction").as_string("1 0 0 0 1 0 0 0 1"), file + ": VTK XML Direction");
  if (spacing.size() != 3 || origin.size() != 3 || direction.size() != 9)
    throw InputError(file + ": VTK XML Spacing/Origin/Direction have the wrong number of values");
  Grid grid;
  grid.dims = whole.size();
  for (int axis = 0; axis < 3; ++axis) grid.spacing[axis] = spacing[size_t(axis)] > 0 && std::isfinite(spacing[size_t(axis)]) ? spacing[size_t(axis)] : 1.0;
  // VTK's Direction is row-major with columns as the index axes, as in Grid.
  for (size_t index = 0; index < 9; ++index) grid.direction[index] = std::isfinite(direction[index]) ? direction[index] : (index % 4 == 0);
  for (int row = 0; row < 3; ++row) {
    double position = origin[size_t(row)];
    for (int axis = 0; axis < 3; ++axis)
      position += grid.direction[size_t(row * 3 + axis)] * grid.spacing[axis] * double(whole.lower[axis]);
    grid.origin[row] = position;
  }

  // Every piece is decoded before the volume is allocated: a few hundred bytes of header can claim
  // a whole extent of gigabytes, which only the pieces' data can confirm.
  struct DecodedPiece {
    Extent extent;
    std::vector<uint8_t> values;
    bool bigEndian;
  };
  std::vector<DecodedPiece> pieces;
  VoxelType type = VoxelType::F32;
  int components = 1;
  std::string arrayName;
  for (pugi::xml_node piece : image.children("Piece")) {
    Extent extent = parseExtent(piece.attribute("Extent").as_string(), file);
    for (int axis = 0; axis < 3; ++axis)
      if (extent.lower[axis] < whole.lower[axis] || extent.upper[axis] > whole.upper[axis])
        throw InputError(file + ": VTK XML piece extent lies outside the whole extent");
    pugi::xml_node pointData = piece.child("PointData");
    if (!pointData) throw UnsupportedError(file + ": VTK XML piece has no PointData (cell data is not read)");
    std::string scalars = pointData.attribute("Scalars").as_string("");
    pugi::xml_node array;
    for (pugi::xml_node candidate : pointData.children("DataArray"))
      if (scalars.empty() || scalars == candidate.attribute("Name").as_string()) {
        array = candidate;
        break;
      }
    if (!array) array = pointData.child("DataArray");
    if (!array) throw InputError(file + ": VTK XML PointData holds no DataArray");
    VoxelType pieceType = vtiType(array.attribute("type").as_string(""), file);
    int64_t pieceComponents = array.attribute("NumberOfComponents").as_llong(1);
    if (pieceComponents < 1 || pieceComponents > 64) throw InputError(file + ": VTK XML NumberOfComponents out of range");
    if (!pieces.empty() && (pieceType != type || pieceComponents != components))
      throw InputError(file + ": VTK XML pieces disagree on the array type");
    if (pieces.empty()) arrayName = array.attribute("Name").as_string("");
    type = pieceType;
    components = int(pieceComponents);
    uint64_t expected = payloadBytes(extent.size(), components, type, file);
    std::string format = array.attribute("format").as_string("ascii");
    DecodedPiece decoded{extent, {}, encoding.bigEndian};
    if (format == "ascii") {
      std::string_view content = array.child_value();
      decoded.values = decodeAsciiValues({reinterpret_cast<const uint8_t*>(content.data()), content.size()}, type,
                                         expected / bytesPerVoxel(type), file);
      decoded.bigEndian = hostIsBigEndian();
    } else if (format == "binary") {
      decoded.values = decodeBinaryBlock(decodeBase64(array.child_value(), file), encoding, expected, file);
    } else if (format == "appended") {
      if (appended.data() == nullptr) throw InputError(file + ": VTK XML array is appended but there is no AppendedData");
      uint64_t offset = array.attribute("offset").as_ullong(0);
      if (offset > appended.size()) throw InputError(file + ": truncated: VTK XML appended offset beyond the data");
      std::string_view start = appended.substr(size_t(offset));
      if (appendedRaw) {
        decoded.values =
            decodeBinaryBlock({reinterpret_cast<const uint8_t*>(start.data()), start.size()}, encoding, expected, file);
      } else {
        // Decode no more than the largest block this array can occupy.
        decoded.values = decodeBinaryBlock(
            decodeBase64(start, file, expected * 2 + 1024 + 8 * encoding.headerBytes * (expected / 1024 + 4)), encoding,
            expected, file);
      }
    } else {
      throw UnsupportedError(file + ": VTK XML data format '" + format + "' is not supported");
    }
    pieces.push_back(std::move(decoded));
  }
  if (pieces.empty()) throw InputError(file + ": VTK XML ImageData has no Piece");
  // Pieces within the whole extent that hold as many voxels as it does cover it (VTK writes them
  // without overlap); fewer leave a part of the volume that no data describes.
  uint64_t covered = 0;
  for (const DecodedPiece& piece : pieces) covered += uint64_t(piece.extent.size().product());
  if (covered < uint64_t(grid.dims.product()))
    throw InputError(file + ": VTK XML pieces hold " + std::to_string(covered) + " of the whole extent's " +
                     std::to_string(grid.dims.product()) + " voxels (truncated or damaged file?)");

  Volume volume = allocateVolume(grid, components, type, file);
  size_t voxelBytes = bytesPerVoxel(type) * size_t(components);
  for (const DecodedPiece& piece : pieces) {
    Index3 size = piece.extent.size();
    for (int64_t z = 0; z < size.z; ++z)
      for (int64_t y = 0; y < size.y; ++y) {
        int64_t first = grid.index(piece.extent.lower[0] - whole.lower[0], piece.extent.lower[1] - whole.lower[1] + y,
                                   piece.extent.lower[2] - whole.lower[2] + z);
        size_t rowOffset = size_t((z * size.y + y) * size.x) * voxelBytes;
        decodeInterleaved(volume, std::span<const uint8_t>(piece.values).subspan(rowOffset, size_t(size.x) * voxelBytes),
                          type, piece.bigEndian, first);
      }
  }
  volume.metadata["format"] = "VTK XML ImageData";
  volume.metadata["vtk.array"] = arrayName;
  if (encoding.compressed) volume.metadata["vtk.compressor"] = compressor;
  return volume;
}

Volume readVti(const std::filesystem::path& path) { return decodeVti(readFileBytes(path), path.string()); }

}  // namespace fathom
