#include "fathom/io/NiftiReader.h"

#include <cmath>
#include <cstring>
#include <sstream>
#include <variant>

#include "fathom/core/Error.h"
#include "fathom/volume/DisplayRange.h"
#include "fathom/core/Memory.h"
#include "fathom/io/Compression.h"
#include "fathom/io/Endian.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {
namespace {

constexpr size_t kNifti1HeaderBytes = 348;
constexpr size_t kNifti2HeaderBytes = 540;

struct StoredLayout {
  VoxelType type;
  int components;  // 3 for RGB24, 4 for RGBA32, else 1
};

StoredLayout layoutOf(int datatype, const std::string& file) {
  switch (datatype) {
    case 2: return {VoxelType::U8, 1};
    case 4: return {VoxelType::I16, 1};
    case 8: return {VoxelType::I32, 1};
    case 16: return {VoxelType::F32, 1};
    case 64: return {VoxelType::F64, 1};
    case 256: return {VoxelType::I8, 1};
    case 512: return {VoxelType::U16, 1};
    case 768: return {VoxelType::U32, 1};
    case 128: return {VoxelType::U8, 3};
    case 2304: return {VoxelType::U8, 4};
    case 32: case 1792: case 2048: throw UnsupportedError(file + ": complex-valued NIfTI data is not supported");
    case 1024: case 1280: throw UnsupportedError(file + ": 64-bit integer NIfTI data is not supported");
    case 1536: throw UnsupportedError(file + ": 128-bit float NIfTI data is not supported");
    default: throw UnsupportedError(file + ": unknown NIfTI datatype " + std::to_string(datatype));
  }
}

std::string formatMatrix(const std::array<std::array<double, 4>, 3>& rows) {
  std::ostringstream text;
  text.precision(9);
  for (int row = 0; row < 3; ++row)
    for (int column = 0; column < 4; ++column) text << (row || column ? " " : "") << rows[size_t(row)][size_t(column)];
  return text.str();
}

std::array<std::array<double, 4>, 3> qformMatrix(const NiftiHeader& header) {
  double b = header.quaternion[0], c = header.quaternion[1], d = header.quaternion[2];
  double a = 1.0 - (b * b + c * c + d * d);
  if (a < 1e-7) {  // b,c,d describe a 180° turn: renormalize, as nifti1_io does
    double norm = std::sqrt(b * b + c * c + d * d);
    if (norm > 0) b /= norm, c /= norm, d /= norm;
    a = 0;
  } else {
    a = std::sqrt(a);
  }
  double qfac = header.pixdim[0] < 0 ? -1.0 : 1.0;
  double dx = std::abs(header.pixdim[1]), dy = std::abs(header.pixdim[2]), dz = std::abs(header.pixdim[3]) * qfac;
  double rotation[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                           {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
                           {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
  std::array<std::array<double, 4>, 3> matrix{};
  for (int row = 0; row < 3; ++row) {
    matrix[size_t(row)][0] = rotation[row][0] * dx;
    matrix[size_t(row)][1] = rotation[row][1] * dy;
    matrix[size_t(row)][2] = rotation[row][2] * dz;
    matrix[size_t(row)][3] = header.qoffset[size_t(row)];
  }
  return matrix;
}

// Spacing, direction and origin from a 3×4 voxel-to-world matrix; a degenerate column falls back
// to pixdim along the index axis.
void applyMatrix(Grid& grid, const std::array<std::array<double, 4>, 3>& matrix, const NiftiHeader& header) {
  for (int axis = 0; axis < 3; ++axis) {
    double norm = 0;
    for (int row = 0; row < 3; ++row) norm += matrix[size_t(row)][size_t(axis)] * matrix[size_t(row)][size_t(axis)];
    norm = std::sqrt(norm);
    if (!(norm > 0) || !std::isfinite(norm)) {
      double fallback = std::abs(header.pixdim[size_t(axis) + 1]);
      grid.spacing[axis] = fallback > 0 && std::isfinite(fallback) ? fallback : 1.0;
      for (int row = 0; row < 3; ++row) grid.direction[size_t(row * 3 + axis)] = row == axis ? 1 : 0;
      continue;
    }
    grid.spacing[axis] = norm;
    for (int row = 0; row < 3; ++row) grid.direction[size_t(row * 3 + axis)] = matrix[size_t(row)][size_t(axis)] / norm;
  }
  for (int row = 0; row < 3; ++row) grid.origin[row] = matrix[size_t(row)][3];
}

// The voxels: bytes in memory (inflated, or given), or raw bytes in the file from an offset on,
// decoded straight from it without a copy.
using NiftiPayload = std::variant<std::span<const uint8_t>, RawPayload>;

Volume buildVolume(const NiftiHeader& header, const NiftiPayload& payload, const std::string& file) {
  StoredLayout layout = layoutOf(header.datatype, file);
  Grid grid;
  grid.dims = {header.dim[1], header.dim[0] >= 2 ? header.dim[2] : 1, header.dim[0] >= 3 ? header.dim[3] : 1};
  int64_t extra = 1;
  for (int axis = 4; axis <= 7; ++axis)
    if (header.dim[0] >= axis && header.dim[size_t(axis)] > 1) {
      if (extra > (int64_t(1) << 20) / header.dim[size_t(axis)])
        throw InputError(file + ": too many volumes in dimensions 4 to 7");
      extra *= header.dim[size_t(axis)];
    }
  if (layout.components > 1 && extra > 1)
    throw UnsupportedError(file + ": RGB NIfTI data with more than one volume is not supported");
  int channels = int(extra) * layout.components;
  uint64_t expected = payloadBytes(grid.dims, channels, layout.type, file);
  const auto* bytes = std::get_if<std::span<const uint8_t>>(&payload);
  if (bytes) requirePayload(bytes->size(), expected, file);

  int spaceUnit = header.xyztUnits & 7;
  grid.unit = spaceUnit == 1 ? "m" : spaceUnit == 2 ? "mm" : spaceUnit == 3 ? "µm" : "";
  for (int axis = 0; axis < 3; ++axis) {
    double step = std::abs(header.pixdim[size_t(axis) + 1]);
    grid.spacing[axis] = step > 0 && std::isfinite(step) ? step : 1.0;
  }
  if (header.sformCode > 0)
    applyMatrix(grid, header.srow, header);
  else if (header.qformCode > 0)
    applyMatrix(grid, qformMatrix(header), header);

  Volume volume = allocateVolume(grid, channels, layout.type, file);
  const bool bigEndian = header.swapped != hostIsBigEndian();
  const uint64_t channelBytes = expected / uint64_t(channels);
  if (bytes) {
    if (layout.components > 1) {
      decodeInterleaved(volume, bytes->first(size_t(expected)), layout.type, bigEndian);
    } else {
      for (int channel = 0; channel < channels; ++channel)
        decodeChannel(volume, channel, bytes->subspan(size_t(channelBytes) * size_t(channel), size_t(channelBytes)),
                      layout.type, bigEndian);
    }
  } else {
    RawPayload raw = std::get<RawPayload>(payload);
    raw.type = layout.type;
    raw.bigEndian = bigEndian;
    if (layout.components > 1) {
      decodeInterleavedFromFile(volume, raw, 0, volume.voxelCount());
    } else {
      const uint64_t first = raw.offset;
      for (int channel = 0; channel < channels; ++channel) {
        raw.offset = first + channelBytes * uint64_t(channel);
        decodeChannelFromFile(volume, channel, raw, 0, volume.voxelCount());
      }
    }
  }
  // NIfTI: a slope of 0 (or a non-finite one) means "no scaling".
  if (header.sclSlope != 0 && std::isfinite(header.sclSlope) && std::isfinite(header.sclInter)) {
    applyRescale(volume, header.sclSlope, header.sclInter);
    if (header.sclSlope != 1 || header.sclInter != 0) {
      volume.metadata["nifti.scl_slope"] = std::to_string(header.sclSlope);
      volume.metadata["nifti.scl_inter"] = std::to_string(header.sclInter);
    }
  }
  if (std::isfinite(header.calMin) && std::isfinite(header.calMax) && header.calMin < header.calMax)
    volume.metadata[kDisplayRangeKey] = formatDisplayRange({header.calMin, header.calMax});
  volume.metadata["format"] = header.version == 1 ? "NIfTI-1" : "NIfTI-2";
  volume.metadata["space"] = "RAS";
  volume.metadata["nifti.qform_code"] = std::to_string(header.qformCode);
  volume.metadata["nifti.sform_code"] = std::to_string(header.sformCode);
  volume.metadata["nifti.sform"] = formatMatrix(header.srow);
  volume.metadata["nifti.qform"] = formatMatrix(qformMatrix(header));
  if (header.intentCode) volume.metadata["nifti.intent_code"] = std::to_string(header.intentCode);
  if (!header.description.empty()) volume.metadata["description"] = header.description;
  if (channels > 1 && layout.components == 1)
    volume.metadata["channels"] = std::to_string(channels) + " volumes from dimensions 4 and up";
  return volume;
}

uint64_t dataOffset(const NiftiHeader& header, const std::string& file) {
  if (!header.singleFile) return 0;
  double minimum = header.version == 1 ? double(kNifti1HeaderBytes) : double(kNifti2HeaderBytes);
  if (!std::isfinite(header.voxOffset) || header.voxOffset > 1e15)
    throw InputError(file + ": invalid vox_offset");
  // Some writers leave vox_offset at 0 for single files; the data then follows the header's
  // 4-byte extension flag.
  return header.voxOffset < minimum ? uint64_t(minimum) + 4 : uint64_t(header.voxOffset);
}

uint64_t expectedPayloadBytes(const NiftiHeader& header, const std::string& file) {
  StoredLayout layout = layoutOf(header.datatype, file);
  uint64_t product = uint64_t(layout.components) * bytesPerVoxel(layout.type);
  for (int64_t axis = 1; axis <= header.dim[0]; ++axis) product = checkedProduct({product, uint64_t(header.dim[size_t(axis)])}, file);
  return product;
}

std::string fixedString(const uint8_t* bytes, size_t length) {
  size_t size = 0;
  while (size < length && bytes[size]) ++size;
  std::string text(reinterpret_cast<const char*>(bytes), size);
  for (char& c : text)
    if (static_cast<unsigned char>(c) < 32) c = ' ';
  return text;
}

}  // namespace

NiftiHeader parseNiftiHeader(std::span<const uint8_t> bytes, const std::string& file) {
  if (bytes.size() < 4) throw InputError(file + ": too short for a NIfTI header");
  NiftiHeader header;
  int32_t sizeNative = loadValue<int32_t>(bytes.data(), false);
  int32_t sizeSwapped = loadValue<int32_t>(bytes.data(), true);
  if (sizeNative == 348 || sizeSwapped == 348) {
    header.version = 1;
    header.swapped = sizeNative != 348;
  } else if (sizeNative == 540 || sizeSwapped == 540) {
    header.version = 2;
    header.swapped = sizeNative != 540;
  } else {
    throw InputError(file + ": not a NIfTI file (sizeof_hdr is " + std::to_string(sizeNative) + ", expected 348 or 540)");
  }
  size_t need = header.version == 1 ? kNifti1HeaderBytes : kNifti2HeaderBytes;
  if (bytes.size() < need)
    throw InputError(file + ": truncated NIfTI header (" + std::to_string(bytes.size()) + " of " + std::to_string(need) +
                     " bytes)");
  const uint8_t* p = bytes.data();
  bool swap = header.swapped;
  auto i16 = [&](size_t offset) { return int64_t(loadValue<int16_t>(p + offset, swap)); };
  auto i32 = [&](size_t offset) { return int64_t(loadValue<int32_t>(p + offset, swap)); };
  auto i64 = [&](size_t offset) { return loadValue<int64_t>(p + offset, swap); };
  auto f32 = [&](size_t offset) { return double(loadValue<float>(p + offset, swap)); };
  auto f64 = [&](size_t offset) { return loadValue<double>(p + offset, swap); };

  if (header.version == 1) {
    std::string magic(reinterpret_cast<const char*>(p + 344), 3);
    if (magic != "n+1" && magic != "ni1") throw InputError(file + ": NIfTI-1 magic is missing (is this ANALYZE 7.5?)");
    header.singleFile = magic == "n+1";
    for (size_t axis = 0; axis < 8; ++axis) header.dim[axis] = i16(40 + 2 * axis);
    header.intentCode = int(i16(68));
    header.datatype = int(i16(70));
    header.bitpix = int(i16(72));
    for (size_t axis = 0; axis < 8; ++axis) header.pixdim[axis] = f32(76 + 4 * axis);
    header.voxOffset = f32(108);
    header.sclSlope = f32(112);
    header.sclInter = f32(116);
    header.xyztUnits = p[123];
    header.calMax = f32(124);
    header.calMin = f32(128);
    header.description = fixedString(p + 148, 80);
    header.qformCode = int(i16(252));
    header.sformCode = int(i16(254));
    for (size_t index = 0; index < 3; ++index) header.quaternion[index] = f32(256 + 4 * index);
    for (size_t index = 0; index < 3; ++index) header.qoffset[index] = f32(268 + 4 * index);
    for (size_t row = 0; row < 3; ++row)
      for (size_t column = 0; column < 4; ++column) header.srow[row][column] = f32(280 + 16 * row + 4 * column);
  } else {
    std::string magic(reinterpret_cast<const char*>(p + 4), 3);
    if (magic != "n+2" && magic != "ni2") throw InputError(file + ": NIfTI-2 magic is missing");
    header.singleFile = magic == "n+2";
    header.datatype = int(i16(12));
    header.bitpix = int(i16(14));
    for (size_t axis = 0; axis < 8; ++axis) header.dim[axis] = i64(16 + 8 * axis);
    for (size_t axis = 0; axis < 8; ++axis) header.pixdim[axis] = f64(104 + 8 * axis);
    int64_t offset = i64(168);
    header.voxOffset = double(offset);
    header.sclSlope = f64(176);
    header.sclInter = f64(184);
    header.calMax = f64(192);
    header.calMin = f64(200);
    header.description = fixedString(p + 240, 80);
    header.qformCode = int(i32(344));
    header.sformCode = int(i32(348));
    for (size_t index = 0; index < 3; ++index) header.quaternion[index] = f64(352 + 8 * index);
    for (size_t index = 0; index < 3; ++index) header.qoffset[index] = f64(376 + 8 * index);
    for (size_t row = 0; row < 3; ++row)
      for (size_t column = 0; column < 4; ++column) header.srow[row][column] = f64(400 + 32 * row + 8 * column);
    header.xyztUnits = int(i32(500));
    header.intentCode = int(i32(504));
  }
  if (header.dim[0] < 1 || header.dim[0] > 7)
    throw InputError(file + ": NIfTI dim[0] is " + std::to_string(header.dim[0]) + ", expected 1 to 7");
  for (int64_t axis = 1; axis <= header.dim[0]; ++axis)
    if (header.dim[size_t(axis)] < 1)
      throw InputError(file + ": NIfTI dim[" + std::to_string(axis) + "] is " + std::to_string(header.dim[size_t(axis)]) +
                       ", expected a positive size");
  return header;
}

Volume decodeNifti(std::span<const uint8_t> bytes, const std::string& file) {
  NiftiHeader header = parseNiftiHeader(bytes, file);
  if (!header.singleFile) throw InputError(file + ": this NIfTI header's data is in a separate .img file");
  uint64_t offset = dataOffset(header, file);
  if (offset > bytes.size()) requirePayload(0, 1, file);
  return buildVolume(header, bytes.subspan(size_t(offset)), file);
}

Volume readNifti(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::vector<uint8_t> prefix = readFilePrefix(path, 4096);
  if (looksGzipped(prefix)) {
    std::vector<uint8_t> compressed = readFileBytes(path);
    std::vector<uint8_t> head = inflatePrefix(compressed, kNifti2HeaderBytes, file);
    NiftiHeader header = parseNiftiHeader(head, file);
    if (!header.singleFile) throw InputError(file + ": a compressed NIfTI header must hold its data (magic n+1/n+2)");
    uint64_t offset = dataOffset(header, file);
    uint64_t payload = expectedPayloadBytes(header, file);
    // Inflate only what the header promises, so a hostile stream cannot expand without bound.
    if (offset + payload < offset) throw InputError(file + ": size overflows 64 bits");
    std::vector<uint8_t> whole = inflateBytes(compressed, offset + payload, true, file);
    return buildVolume(header, std::span<const uint8_t>(whole).subspan(size_t(offset)), file);
  }
  NiftiHeader header = parseNiftiHeader(prefix, file);
  uint64_t expected = expectedPayloadBytes(header, file);
  if (header.singleFile) {
    uint64_t offset = dataOffset(header, file);
    uint64_t size = fileSizeOf(path);
    if (offset > size) requirePayload(0, expected, file);
    requirePayload(size - offset, expected, file);
    return buildVolume(header, RawPayload{path, offset}, file);
  }
  // A .hdr/.img pair: the data sits in the .img next to it (maybe gzipped).
  std::filesystem::path image = path;
  image.replace_extension(".img");
  if (!std::filesystem::exists(image)) {
    std::filesystem::path gz = image;
    gz += ".gz";
    if (!std::filesystem::exists(gz)) throw IoError(file + ": its data file " + image.string() + " does not exist");
    image = gz;
  }
  if (!looksGzipped(readFilePrefix(image, 2))) {
    requirePayload(fileSizeOf(image), expected, image.string());
    return buildVolume(header, RawPayload{image, 0}, file);
  }
  std::vector<uint8_t> data = inflateBytes(readFileBytes(image), expected, true, image.string());
  requirePayload(data.size(), expected, image.string());
  return buildVolume(header, std::span<const uint8_t>(data), file);
}

}  // namespace fathom
