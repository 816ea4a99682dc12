#include "fathom/io/OmeZarrReader.h"

#include <blosc.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"
#include "fathom/io/Compression.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/VoxelDecoding.h"
#include "fathom/volume/DisplayRange.h"

namespace fathom {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// Metadata documents are small; a huge one is not metadata.
constexpr uint64_t kLargestMetadata = 16u << 20;

std::optional<json> readJson(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return std::nullopt;
  if (fileSizeOf(path) > kLargestMetadata) throw InputError(path.string() + ": larger than 16 MiB, not Zarr metadata");
  const std::vector<uint8_t> bytes = readFileBytes(path);
  json document = json::parse(bytes.begin(), bytes.end(), nullptr, false);
  if (document.is_discarded() || !document.is_object()) throw InputError(path.string() + ": not a JSON object");
  return document;
}

// Typed access to a metadata value, with the file and key in the message.
template <class T>
T field(const json& object, const char* key, const fs::path& file) {
  auto found = object.find(key);
  if (found == object.end()) throw InputError(file.string() + ": missing \"" + key + "\"");
  try {
    return found->get<T>();
  } catch (const json::exception&) {
    throw InputError(file.string() + ": \"" + key + "\" has the wrong type");
  }
}

struct DataType {
  VoxelType type = VoxelType::U8;
  bool bigEndian = false;
};

// NumPy's type strings as Zarr v2 writes them: "<u2", "|u1", ">f4".
DataType parseDataType(const std::string& text, const fs::path& file) {
  if (text.size() < 3 || (text[0] != '<' && text[0] != '>' && text[0] != '|'))
    throw UnsupportedError(file.string() + ": data type \"" + text + "\" (expected e.g. \"<u2\")");
  DataType result;
  result.bigEndian = text[0] == '>';
  const std::string kind = text.substr(1);
  static const std::pair<const char*, VoxelType> kTypes[] = {{"u1", VoxelType::U8},  {"i1", VoxelType::I8},
                                                             {"u2", VoxelType::U16}, {"i2", VoxelType::I16},
                                                             {"u4", VoxelType::U32}, {"i4", VoxelType::I32},
                                                             {"f4", VoxelType::F32}, {"f8", VoxelType::F64},
                                                             {"b1", VoxelType::U8}};
  for (const auto& [name, type] : kTypes)
    if (kind == name) {
      result.type = type;
      return result;
    }
  throw UnsupportedError(file.string() + ": data type \"" + text + "\" is not read (u1-u4, i1-i4, f4, f8, b1)");
}

enum class Codec { None, Zlib, Gzip, Blosc, Zstd };

struct ArrayMeta {
  fs::path folder;
  std::vector<int64_t> shape, chunks;
  DataType dataType;
  Codec codec = Codec::None;
  double fill = 0;
  bool fortranOrder = false;
  char separator = '.';
};

ArrayMeta readArrayMeta(const fs::path& folder) {
  const fs::path file = folder / ".zarray";
  std::optional<json> meta = readJson(file);
  if (!meta) throw InputError(folder.string() + ": no .zarray (not a Zarr v2 array)");
  ArrayMeta array;
  array.folder = folder;
  if (field<int>(*meta, "zarr_format", file) != 2) throw UnsupportedError(file.string() + ": zarr_format other than 2");
  array.shape = field<std::vector<int64_t>>(*meta, "shape", file);
  array.chunks = field<std::vector<int64_t>>(*meta, "chunks", file);
  if (array.shape.empty() || array.shape.size() > 5 || array.chunks.size() != array.shape.size())
    throw InputError(file.string() + ": shape and chunks must have the same 1 to 5 axes");
  for (size_t axis = 0; axis < array.shape.size(); ++axis)
    if (array.shape[axis] < 1 || array.chunks[axis] < 1 || array.chunks[axis] > (int64_t(1) << 24) ||
        array.shape[axis] > (int64_t(1) << 40))
      throw InputError(file.string() + ": shape or chunk size out of range on axis " + std::to_string(axis));
  array.dataType = parseDataType(field<std::string>(*meta, "dtype", file), file);
  const json& compressor = (*meta)["compressor"];
  if (!compressor.is_null()) {
    const std::string id = compressor.is_object() && compressor.contains("id") && compressor["id"].is_string()
                               ? compressor["id"].get<std::string>()
                               : "";
    if (id == "zlib") array.codec = Codec::Zlib;
    else if (id == "gzip") array.codec = Codec::Gzip;
    else if (id == "blosc") array.codec = Codec::Blosc;
    else if (id == "zstd") array.codec = Codec::Zstd;
    else throw UnsupportedError(file.string() + ": compressor \"" + id + "\" is not read (zlib, gzip, blosc, zstd)");
  }
  if (meta->contains("filters") && !(*meta)["filters"].is_null() && !(*meta)["filters"].empty())
    throw UnsupportedError(file.string() + ": filters are not read");
  const json& fill = (*meta)["fill_value"];
  if (fill.is_number()) array.fill = fill.get<double>();
  else if (fill.is_string() && fill.get<std::string>() == "NaN") array.fill = NAN;
  array.fortranOrder = meta->value("order", std::string("C")) == "F";
  const std::string separator = meta->value("dimension_separator", std::string("."));
  if (separator != "." && separator != "/") throw InputError(file.string() + ": dimension_separator must be . or /");
  array.separator = separator[0];
  return array;
}

// The chunk's bytes decoded, exactly `expected` of them; an empty vector when the chunk is absent
// (it is then all fill value).
std::vector<uint8_t> decodeChunk(const ArrayMeta& array, const fs::path& path, uint64_t expected) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return {};
  const std::vector<uint8_t> stored = readFileBytes(path);
  const std::string name = path.string();
  std::vector<uint8_t> bytes;
  switch (array.codec) {
    case Codec::None: bytes = stored; break;
    case Codec::Zlib:
    case Codec::Gzip: bytes = inflateBytes(stored, expected, true, name); break;
    case Codec::Blosc: {
      size_t claimed = 0, compressed = 0, block = 0;
      if (stored.size() < BLOSC_MIN_HEADER_LENGTH) throw InputError(name + ": blosc chunk shorter than its header");
      blosc_cbuffer_sizes(stored.data(), &claimed, &compressed, &block);
      if (claimed != expected || compressed > stored.size())
        throw InputError(name + ": blosc chunk holds " + std::to_string(claimed) + " bytes, the array's chunks " +
                         std::to_string(expected));
      bytes.resize(expected);
      if (blosc_decompress_ctx(stored.data(), bytes.data(), bytes.size(), 1) != int(expected))
        throw InputError(name + ": damaged blosc chunk");
      break;
    }
    case Codec::Zstd: {
      const unsigned long long claimed = ZSTD_getFrameContentSize(stored.data(), stored.size());
      if (claimed != ZSTD_CONTENTSIZE_UNKNOWN && claimed != expected)
        throw InputError(name + ": zstd chunk holds " + std::to_string(claimed) + " bytes, the array's chunks " +
                         std::to_string(expected));
      bytes.resize(expected);
      const size_t produced = ZSTD_decompress(bytes.data(), bytes.size(), stored.data(), stored.size());
      if (ZSTD_isError(produced) || produced != expected) throw InputError(name + ": damaged zstd chunk");
      break;
    }
  }
  if (bytes.size() != expected)
    throw InputError(name + ": chunk holds " + std::to_string(bytes.size()) + " bytes, expected " + std::to_string(expected));
  return bytes;
}

struct Axes {
  std::vector<std::string> names;  // per array axis: "t", "c", "z", "y", "x"
  std::vector<std::string> units;
};

// v0.4: [{"name": "z", "type": "space", "unit": "micrometer"}, ...]; v0.3: ["z", "y", "x"];
// older stores name none (t, c, z, y, x, the last axes kept).
Axes readAxes(const json& multiscale, size_t count, const fs::path& file) {
  Axes axes;
  if (multiscale.contains("axes") && multiscale["axes"].is_array()) {
    for (const json& axis : multiscale["axes"]) {
      if (axis.is_string()) axes.names.push_back(axis.get<std::string>()), axes.units.emplace_back();
      else if (axis.is_object()) {
        axes.names.push_back(axis.value("name", std::string()));
        axes.units.push_back(axis.contains("unit") && axis["unit"].is_string() ? axis["unit"].get<std::string>() : "");
      } else {
        throw InputError(file.string() + ": multiscales axes must be names or objects");
      }
    }
  } else {
    static const char* kDefault[] = {"t", "c", "z", "y", "x"};
    for (size_t axis = 5 - std::min<size_t>(count, 5); axis < 5; ++axis) axes.names.push_back(kDefault[axis]), axes.units.emplace_back();
  }
  if (axes.names.size() != count)
    throw InputError(file.string() + ": " + std::to_string(axes.names.size()) + " axes named for an array of " +
                     std::to_string(count));
  for (auto& name : axes.names)
    for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
  return axes;
}

std::string lengthUnit(const std::string& ngff) {
  if (ngff == "micrometer" || ngff == "micron") return "µm";
  if (ngff == "nanometer") return "nm";
  if (ngff == "millimeter") return "mm";
  if (ngff == "centimeter") return "cm";
  if (ngff == "meter") return "m";
  return ngff;
}

// scale and translation of one dataset (and of the whole multiscale, composed after it).
void applyTransforms(const json& transforms, std::vector<double>& scale, std::vector<double>& translation,
                     const fs::path& file) {
  if (!transforms.is_array()) return;
  for (const json& transform : transforms) {
    const std::string type = transform.value("type", std::string());
    const char* key = type == "scale" ? "scale" : type == "translation" ? "translation" : nullptr;
    if (!key) continue;  // identity, or a path-based transform: nothing to compose
    if (!transform.contains(key)) continue;
    std::vector<double> values;
    try {
      values = transform[key].get<std::vector<double>>();
    } catch (const json::exception&) {
      throw InputError(file.string() + ": " + type + " must be a list of numbers");
    }
    if (values.size() != scale.size()) throw InputError(file.string() + ": " + type + " has the wrong number of axes");
    for (size_t axis = 0; axis < values.size(); ++axis) {
      if (type == "scale") scale[axis] *= values[axis], translation[axis] *= values[axis];
      else translation[axis] += values[axis];
    }
  }
}

// The folder and attributes of the image: the store itself, or bioformats2raw's first series.
std::pair<fs::path, json> findImage(const fs::path& store) {
  std::optional<json> attributes = readJson(store / ".zattrs");
  if (attributes && attributes->contains("multiscales")) return {store, *attributes};
  if (attributes && attributes->contains("bioformats2raw.layout")) {
    std::optional<json> first = readJson(store / "0" / ".zattrs");
    if (first && first->contains("multiscales")) return {store / "0", *first};
  }
  if (fs::is_regular_file(store / ".zarray")) return {store, json::object()};  // a bare array
  throw InputError(store.string() + ": a Zarr store without OME multiscales metadata (.zattrs)");
}

}  // namespace

bool isZarrStore(const fs::path& folder) {
  std::error_code error;
  return fs::is_regular_file(folder / ".zgroup", error) || fs::is_regular_file(folder / ".zattrs", error) ||
         fs::is_regular_file(folder / ".zarray", error);
}

Volume readOmeZarr(const fs::path& store, const ReadOptions& options) {
  const std::string name = store.string();
  auto [imageFolder, attributes] = findImage(store);
  const fs::path attributesFile = imageFolder / ".zattrs";
  json multiscale = json::object();
  fs::path arrayFolder = imageFolder;
  int levels = 1;
  if (attributes.contains("multiscales")) {
    if (!attributes["multiscales"].is_array() || attributes["multiscales"].empty() || !attributes["multiscales"][0].is_object())
      throw InputError(attributesFile.string() + ": multiscales must be a non-empty list");
    multiscale = attributes["multiscales"][0];
    const json& datasets = multiscale["datasets"];
    if (!datasets.is_array() || datasets.empty()) throw InputError(attributesFile.string() + ": multiscales without datasets");
    levels = int(datasets.size());
    if (options.level < 0 || options.level >= levels)
      throw ParameterError(name + ": level " + std::to_string(options.level) + " does not exist (the pyramid has " +
                           std::to_string(levels) + ", 0 to " + std::to_string(levels - 1) + ")");
    const json& dataset = datasets[size_t(options.level)];
    const std::string path = dataset.is_object() ? dataset.value("path", std::string()) : std::string();
    if (path.empty() || path.find("..") != std::string::npos || path.front() == '/')
      throw InputError(attributesFile.string() + ": dataset path \"" + path + "\" is not a folder inside the store");
    arrayFolder = imageFolder / path;
  }
  const ArrayMeta array = readArrayMeta(arrayFolder);
  const size_t axisCount = array.shape.size();
  const Axes axes = readAxes(multiscale, axisCount, attributesFile);

  // Which array axis is x, y, z, c, t (-1: absent).
  auto axisOf = [&](const char* axisName) {
    for (size_t axis = 0; axis < axisCount; ++axis)
      if (axes.names[axis] == axisName) return int(axis);
    return -1;
  };
  const int xAxis = axisOf("x"), yAxis = axisOf("y"), zAxis = axisOf("z"), cAxis = axisOf("c"), tAxis = axisOf("t");
  if (xAxis < 0 || yAxis < 0) throw UnsupportedError(name + ": the image has no x and y axes");

  std::vector<double> scale(axisCount, 1.0), translation(axisCount, 0.0);
  if (multiscale.contains("datasets")) {
    applyTransforms(multiscale["datasets"][size_t(options.level)]["coordinateTransformations"], scale, translation,
                    attributesFile);
    applyTransforms(multiscale["coordinateTransformations"], scale, translation, attributesFile);
  }

  Grid grid;
  const int spatial[3] = {xAxis, yAxis, zAxis};
  for (int axis = 0; axis < 3; ++axis) {
    const int arrayAxis = spatial[axis];
    grid.dims[axis] = arrayAxis < 0 ? 1 : array.shape[size_t(arrayAxis)];
    grid.spacing[axis] = arrayAxis < 0 ? 1.0 : scale[size_t(arrayAxis)];
    grid.origin[axis] = arrayAxis < 0 ? 0.0 : translation[size_t(arrayAxis)];
  }
  grid.unit = lengthUnit(axes.units[size_t(xAxis)]);
  const int64_t channels = cAxis < 0 ? 1 : array.shape[size_t(cAxis)];
  if (channels > 64) throw UnsupportedError(name + ": " + std::to_string(channels) + " channels (at most 64 are read)");
  Volume volume = allocateVolume(grid, int(channels), array.dataType.type, name);

  // Chunks are independent: each is read, decoded and copied into its part of the volume by one
  // task. Only chunks of the first time point are read.
  const size_t itemBytes = bytesPerVoxel(array.dataType.type);
  std::vector<int64_t> chunkCounts(axisCount);
  int64_t chunkTotal = 1;
  for (size_t axis = 0; axis < axisCount; ++axis) {
    chunkCounts[axis] = axis == size_t(tAxis) ? 1 : (array.shape[axis] + array.chunks[axis] - 1) / array.chunks[axis];
    chunkTotal *= chunkCounts[axis];
  }
  int64_t chunkVoxels = 1;
  for (int64_t extent : array.chunks) chunkVoxels *= extent;
  checkAllocation(uint64_t(chunkVoxels) * itemBytes * 2, name);
  parallelFor(0, chunkTotal, 1, [&](int64_t begin, int64_t end) {
    std::vector<float> values(static_cast<size_t>(chunkVoxels));
    for (int64_t flat = begin; flat < end; ++flat) {
      std::vector<int64_t> chunk(axisCount);
      int64_t rest = flat;
      for (size_t axis = axisCount; axis-- > 0;) chunk[axis] = rest % chunkCounts[axis], rest /= chunkCounts[axis];
      std::string key;
      for (size_t axis = 0; axis < axisCount; ++axis) key += (axis ? std::string(1, array.separator) : "") + std::to_string(chunk[axis]);
      const fs::path chunkPath = array.folder / key;
      std::vector<uint8_t> bytes = decodeChunk(array, chunkPath, uint64_t(chunkVoxels) * itemBytes);
      if (bytes.empty()) std::fill(values.begin(), values.end(), float(array.fill));
      else convertToFloat(array.dataType.type, bytes.data(), size_t(chunkVoxels), array.dataType.bigEndian, values.data());
      // Strides of the chunk's elements: C order (last axis fastest) or Fortran (first fastest).
      std::vector<int64_t> stride(axisCount);
      int64_t step = 1;
      for (size_t i = 0; i < axisCount; ++i) {
        const size_t axis = array.fortranOrder ? i : axisCount - 1 - i;
        stride[axis] = step;
        step *= array.chunks[axis];
      }
      // Walk the part of the chunk inside the array (edge chunks are padded).
      std::vector<int64_t> extent(axisCount), position(axisCount, 0);
      for (size_t axis = 0; axis < axisCount; ++axis)
        extent[axis] = axis == size_t(tAxis) ? 1
                                             : std::min(array.chunks[axis], array.shape[axis] - chunk[axis] * array.chunks[axis]);
      while (true) {
        int64_t source = 0;
        int64_t index[5] = {0, 0, 0, 0, 0};
        for (size_t axis = 0; axis < axisCount; ++axis) {
          source += position[axis] * stride[axis];
          index[axis] = chunk[axis] * array.chunks[axis] + position[axis];
        }
        const int64_t x = index[xAxis], y = index[yAxis], z = zAxis < 0 ? 0 : index[zAxis];
        const int channel = cAxis < 0 ? 0 : int(index[cAxis]);
        volume.at(x, y, z, channel) = values[size_t(source)];
        size_t axis = axisCount;
        while (axis-- > 0) {
          if (++position[axis] < extent[axis]) break;
          position[axis] = 0;
        }
        if (axis == size_t(-1)) break;
      }
    }
  });

  volume.metadata["format"] = "OME-Zarr";
  volume.metadata["zarr.levels"] = std::to_string(levels);
  volume.metadata["zarr.level"] = std::to_string(options.level);
  if (tAxis >= 0 && array.shape[size_t(tAxis)] > 1)
    volume.metadata["frames"] = std::to_string(array.shape[size_t(tAxis)]) + " time frames; only the first is loaded";
  // omero: the channels' display windows and colors, as the acquisition software left them.
  if (attributes.contains("omero") && attributes["omero"].is_object() && attributes["omero"].contains("channels") &&
      attributes["omero"]["channels"].is_array()) {
    const json& list = attributes["omero"]["channels"];
    for (size_t channel = 0; channel < list.size() && channel < size_t(channels); ++channel) {
      const json& entry = list[channel];
      if (!entry.is_object()) continue;
      if (entry.contains("color") && entry["color"].is_string())
        volume.metadata["omero.color." + std::to_string(channel)] = entry["color"].get<std::string>();
      if (entry.contains("window") && entry["window"].is_object()) {
        const json& window = entry["window"];
        if (window.contains("start") && window.contains("end") && window["start"].is_number() && window["end"].is_number()) {
          const std::array<double, 2> range{window["start"].get<double>(), window["end"].get<double>()};
          if (channel == 0 && std::isfinite(range[0]) && std::isfinite(range[1]) && range[0] < range[1])
            volume.metadata[kDisplayRangeKey] = formatDisplayRange(range);
        }
      }
    }
  }
  return volume;
}

}  // namespace fathom
