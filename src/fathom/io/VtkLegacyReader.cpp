#include "fathom/io/VtkLegacyReader.h"

#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/TextValues.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {
namespace {

VoxelType vtkType(const std::string& name, const std::string& file) {
  std::string type = toLower(name);
  if (type == "unsigned_char" || type == "vtktypeuint8") return VoxelType::U8;
  if (type == "char" || type == "signed_char" || type == "vtktypeint8") return VoxelType::I8;
  if (type == "unsigned_short" || type == "vtktypeuint16") return VoxelType::U16;
  if (type == "short" || type == "vtktypeint16") return VoxelType::I16;
  if (type == "unsigned_int" || type == "vtktypeuint32") return VoxelType::U32;
  if (type == "int" || type == "vtktypeint32") return VoxelType::I32;
  if (type == "float" || type == "vtktypefloat32") return VoxelType::F32;
  if (type == "double" || type == "vtktypefloat64") return VoxelType::F64;
  throw UnsupportedError(file + ": VTK data type '" + name + "' is not supported");
}

}  // namespace

VtkLegacyHeader parseVtkLegacyHeader(std::span<const uint8_t> bytes, const std::string& file) {
  std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  VtkLegacyHeader header;
  size_t position = 0;
  std::string_view line;
  if (!nextLine(text, position, line) || line.substr(0, 14) != "# vtk DataFile")
    throw InputError(file + ": not a legacy VTK file (no '# vtk DataFile' line)");
  if (!nextLine(text, position, line)) throw InputError(file + ": truncated VTK header");
  header.title = std::string(trim(line)).substr(0, 256);
  auto nextWords = [&]() -> std::vector<std::string> {
    while (nextLine(text, position, line)) {
      auto words = splitWords(line);
      if (!words.empty()) return words;
    }
    return {};
  };
  auto words = nextWords();
  if (words.empty()) throw InputError(file + ": truncated VTK header");
  std::string mode = toLower(words[0]);
  if (mode != "ascii" && mode != "binary") throw InputError(file + ": VTK file type must be ASCII or BINARY, got '" + words[0] + "'");
  header.binary = mode == "binary";
  words = nextWords();
  if (words.size() < 2 || toLower(words[0]) != "dataset")
    throw InputError(file + ": expected a DATASET line in the VTK header");
  if (toLower(words[1]) != "structured_points")
    throw UnsupportedError(file + ": VTK dataset " + words[1] + " is not supported (only STRUCTURED_POINTS is a volume)");
  bool sawDims = false;
  int64_t pointCount = -1;
  while (true) {
    words = nextWords();
    if (words.empty()) throw InputError(file + ": truncated VTK header: no point data");
    std::string key = toLower(words[0]);
    std::string context = file + ": VTK " + words[0];
    auto three = [&]() {
      if (words.size() < 4) throw InputError(context + " needs three values");
      return std::array<double, 3>{parseDouble(words[1], context), parseDouble(words[2], context), parseDouble(words[3], context)};
    };
    if (key == "dimensions") {
      if (words.size() < 4) throw InputError(context + " needs three values");
      header.dims = {parseInteger(words[1], context), parseInteger(words[2], context), parseInteger(words[3], context)};
      if (header.dims.x < 1 || header.dims.y < 1 || header.dims.z < 1)
        throw InputError(context + ": dimensions must be positive");
      sawDims = true;
    } else if (key == "spacing" || key == "aspect_ratio") {
      auto values = three();
      header.spacing = {values[0], values[1], values[2]};
    } else if (key == "origin") {
      auto values = three();
      header.origin = {values[0], values[1], values[2]};
    } else if (key == "point_data") {
      if (words.size() < 2) throw InputError(context + " needs a count");
      pointCount = parseInteger(words[1], context);
    } else if (key == "cell_data") {
      throw UnsupportedError(file + ": VTK cell data before point data is not supported");
    } else if (key == "field") {
      throw UnsupportedError(file + ": VTK FIELD data is not supported (use SCALARS)");
    } else if (key == "scalars" || key == "vectors" || key == "color_scalars") {
      if (pointCount < 0) throw InputError(file + ": VTK " + words[0] + " before POINT_DATA");
      if (words.size() < 3) throw InputError(context + " needs a name and a type (or component count)");
      header.arrayName = words[1];
      if (key == "color_scalars") {
        header.colorScalars = true;
        int64_t components = parseInteger(words[2], context);
        if (components < 1 || components > 4) throw InputError(context + ": 1 to 4 color components");
        header.components = int(components);
        header.type = header.binary ? VoxelType::U8 : VoxelType::F32;
      } else {
        header.type = vtkType(words[2], file);
        header.components = key == "vectors" ? 3 : 1;
        if (key == "scalars" && words.size() >= 4) {
          int64_t components = parseInteger(words[3], context);
          if (components < 1 || components > 4) throw InputError(context + ": numComp must be 1 to 4");
          header.components = int(components);
        }
      }
      header.dataOffset = position;
      if (key == "scalars") {
        // An optional LOOKUP_TABLE line follows the SCALARS line.
        size_t peek = position;
        std::string_view next;
        while (nextLine(text, peek, next) && trim(next).empty()) {}
        if (toLower(trim(next)).rfind("lookup_table", 0) == 0) header.dataOffset = peek;
      }
      break;
    }
    // Anything else (METADATA, INFORMATION...) before the data is ignored.
  }
  if (!sawDims) throw InputError(file + ": VTK header has no DIMENSIONS");
  if (pointCount < 0 || uint64_t(pointCount) != checkedProduct({uint64_t(header.dims.x), uint64_t(header.dims.y),
                                                                 uint64_t(header.dims.z)}, file))
    throw InputError(file + ": VTK POINT_DATA " + std::to_string(pointCount) + " does not match DIMENSIONS " +
                     std::to_string(header.dims.x) + " x " + std::to_string(header.dims.y) + " x " +
                     std::to_string(header.dims.z));
  return header;
}

Volume decodeVtkLegacy(std::span<const uint8_t> bytes, const std::string& file) {
  VtkLegacyHeader header = parseVtkLegacyHeader(bytes, file);
  Grid grid;
  grid.dims = header.dims;
  for (int axis = 0; axis < 3; ++axis) {
    double step = std::abs(header.spacing[axis]);
    grid.spacing[axis] = step > 0 && std::isfinite(step) ? step : 1.0;
    if (header.spacing[axis] < 0) grid.direction[size_t(axis * 4)] = -1;
    grid.origin[axis] = std::isfinite(header.origin[axis]) ? header.origin[axis] : 0.0;
  }
  uint64_t expected = payloadBytes(grid.dims, header.components, header.type, file);
  auto data = bytes.subspan(std::min(header.dataOffset, bytes.size()));
  Volume volume;
  if (header.binary) {
    requirePayload(data.size(), expected, file);
    volume = allocateVolume(grid, header.components, header.type, file);
    decodeInterleaved(volume, data.first(size_t(expected)), header.type, true);
  } else {
    uint64_t count = expected / bytesPerVoxel(header.type);
    std::vector<uint8_t> values = decodeAsciiValues(data, header.type, count, file);
    volume = allocateVolume(grid, header.components, header.type, file);
    decodeInterleaved(volume, values, header.type, hostIsBigEndian());
  }
  volume.metadata["format"] = "VTK legacy";
  volume.metadata["vtk.title"] = header.title;
  volume.metadata["vtk.array"] = header.arrayName;
  if (uint64_t(data.size()) > expected && header.binary)
    volume.metadata["vtk.trailing_bytes"] = std::to_string(data.size() - expected);
  return volume;
}

Volume readVtkLegacy(const std::filesystem::path& path) {
  return decodeVtkLegacy(readFileBytes(path), path.string());
}

}  // namespace fathom
