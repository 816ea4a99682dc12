#include "fathom/io/SlcReader.h"

#include <cctype>
#include <charconv>
#include <cmath>

#include "fathom/core/Error.h"
#include "fathom/io/FileBytes.h"
#include "fathom/io/HeaderText.h"
#include "fathom/io/VoxelDecoding.h"

namespace fathom {
namespace {

// fscanf-like reading of white-space separated numbers from a byte buffer.
class NumberCursor {
 public:
  NumberCursor(std::span<const uint8_t> bytes, const std::string& file) : bytes_(bytes), file_(file) {}
  std::string_view word() {
    while (position_ < bytes_.size() && std::isspace(bytes_[position_])) ++position_;
    size_t start = position_;
    while (position_ < bytes_.size() && !std::isspace(bytes_[position_]) && bytes_[position_] != 'X' && position_ - start < 64)
      ++position_;
    if (start == position_) throw InputError(file_ + ": truncated SLC header");
    return {reinterpret_cast<const char*>(bytes_.data()) + start, position_ - start};
  }
  int64_t integer() {
    std::string_view text = word();
    int64_t value = 0;
    auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size())
      throw InputError(file_ + ": SLC header value '" + printableExcerpt(text) + "' is not an integer");
    return value;
  }
  double number() {
    std::string text(word());
    char* end = nullptr;
    double value = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size()) throw InputError(file_ + ": SLC header value '" + printableExcerpt(text) + "' is not a number");
    return value;
  }
  // Skips white space and the 'X' that ends a size field.
  void expectX() {
    while (position_ < bytes_.size() && std::isspace(bytes_[position_])) ++position_;
    if (position_ >= bytes_.size() || bytes_[position_] != 'X') throw InputError(file_ + ": malformed SLC file (expected 'X')");
    ++position_;
  }
  size_t position() const { return position_; }
  void skip(uint64_t count) {
    if (count > bytes_.size() - position_) throw InputError(file_ + ": truncated SLC file");
    position_ += size_t(count);
  }

 private:
  std::span<const uint8_t> bytes_;
  const std::string& file_;
  size_t position_ = 0;
};

// vtkSLCReader's run-length code: a byte n (low 7 bits = count, 0 ends); with the high bit set,
// n literal bytes follow, otherwise one byte repeated n times.
// Returns how many bytes at the slice's end the runs left out: real files (VTK's embryo.slc) end
// some slices a byte short, which VTK's reader accepts; up to one row short is repaired with 0.
size_t decodeRunLength(std::span<const uint8_t> input, std::span<uint8_t> output, size_t rowBytes, const std::string& file) {
  size_t in = 0, out = 0;
  while (in < input.size()) {
    uint8_t code = input[in++];
    size_t count = code & 0x7f;
    if (count == 0) break;
    if (count > output.size() - out) throw InputError(file + ": SLC run-length data overflows the slice");
    if (code & 0x80) {
      if (count > input.size() - in) throw InputError(file + ": truncated SLC run-length data");
      std::copy(input.begin() + ptrdiff_t(in), input.begin() + ptrdiff_t(in + count), output.begin() + ptrdiff_t(out));
      in += count;
    } else {
      if (in >= input.size()) throw InputError(file + ": truncated SLC run-length data");
      std::fill(output.begin() + ptrdiff_t(out), output.begin() + ptrdiff_t(out + count), input[in++]);
    }
    out += count;
  }
  if (out < output.size() && output.size() - out <= rowBytes) {
    std::fill(output.begin() + ptrdiff_t(out), output.end(), uint8_t(0));
    return output.size() - out;
  }
  if (out != output.size())
    throw InputError(file + ": SLC slice decodes to " + std::to_string(out) + " bytes, expected " + std::to_string(output.size()));
  return 0;
}

}  // namespace

SlcHeader parseSlcHeader(std::span<const uint8_t> bytes, const std::string& file) {
  NumberCursor cursor(bytes, file);
  SlcHeader header;
  if (cursor.integer() != 11111) throw InputError(file + ": not an SLC file (magic is not 11111)");
  header.dims = {cursor.integer(), cursor.integer(), cursor.integer()};
  if (header.dims.x < 1 || header.dims.y < 1 || header.dims.z < 1 || header.dims.x > (1 << 20) ||
      header.dims.y > (1 << 20) || header.dims.z > (1 << 20))
    throw InputError(file + ": SLC dimensions out of range");
  header.bitsPerVoxel = int(cursor.integer());
  if (header.bitsPerVoxel != 8)
    throw UnsupportedError(file + ": SLC with " + std::to_string(header.bitsPerVoxel) + " bits per voxel is not supported");
  header.spacing = {cursor.number(), cursor.number(), cursor.number()};
  header.unit = int(cursor.integer());
  header.dataOrigin = int(cursor.integer());
  header.modality = int(cursor.integer());
  header.compression = int(cursor.integer());
  if (header.compression != 0 && header.compression != 1)
    throw UnsupportedError(file + ": SLC compression " + std::to_string(header.compression) + " is not supported");
  header.iconWidth = cursor.integer();
  header.iconHeight = cursor.integer();
  if (header.iconWidth < 0 || header.iconHeight < 0 || header.iconWidth > 65536 || header.iconHeight > 65536)
    throw InputError(file + ": SLC icon size out of range");
  cursor.expectX();
  cursor.skip(uint64_t(header.iconWidth) * uint64_t(header.iconHeight) * 3);
  header.dataOffset = cursor.position();
  return header;
}

Volume decodeSlc(std::span<const uint8_t> bytes, const std::string& file) {
  SlcHeader header = parseSlcHeader(bytes, file);
  Grid grid;
  grid.dims = header.dims;
  for (int axis = 0; axis < 3; ++axis)
    grid.spacing[axis] = header.spacing[axis] > 0 && std::isfinite(header.spacing[axis]) ? header.spacing[axis] : 1.0;
  static const char* units[] = {"m", "mm", "µm", "ft", "in"};
  if (header.unit >= 0 && header.unit < 5) grid.unit = units[header.unit];
  uint64_t plane = uint64_t(grid.dims.x) * uint64_t(grid.dims.y);
  // Uncompressed data must be in the file; RLE needs at least 2 bytes per 127 voxels.
  uint64_t minimum = header.compression ? (plane / 127 + 1) * 2 * uint64_t(grid.dims.z) : plane * uint64_t(grid.dims.z);
  requirePayload(bytes.size() - header.dataOffset, minimum, file);
  Volume volume = allocateVolume(grid, 1, VoxelType::U8, file);
  NumberCursor cursor(bytes, file);
  cursor.skip(header.dataOffset);
  std::vector<uint8_t> slice(static_cast<size_t>(plane));
  int64_t shortSlices = 0;
  size_t mostMissing = 0;
  for (int64_t z = 0; z < grid.dims.z; ++z) {
    int64_t size = cursor.integer();
    cursor.expectX();
    if (size < 0 || uint64_t(size) > bytes.size() - cursor.position())
      throw InputError(file + ": truncated: SLC slice " + std::to_string(z) + " is cut short");
    auto data = bytes.subspan(cursor.position(), size_t(size));
    if (header.compression) {
      const size_t missing = decodeRunLength(data, slice, size_t(grid.dims.x), file);
      shortSlices += missing > 0;
      mostMissing = std::max(mostMissing, missing);
    } else {
      if (uint64_t(size) < plane) requirePayload(uint64_t(size), plane, file);
      std::copy(data.begin(), data.begin() + ptrdiff_t(plane), slice.begin());
    }
    cursor.skip(uint64_t(size));
    decodeChannel(volume, 0, slice, VoxelType::U8, false, z * int64_t(plane));
  }
  volume.metadata["format"] = "SLC";
  volume.metadata["slc.origin_code"] = std::to_string(header.dataOrigin);
  volume.metadata["slc.modality_code"] = std::to_string(header.modality);
  volume.metadata["slc.compression"] = header.compression ? "run-length" : "none";
  if (shortSlices)
    volume.metadata["repaired"] = std::to_string(shortSlices) + " run-length slice(s) ended up to " + std::to_string(mostMissing) +
                                  " byte(s) short; the missing voxels are 0, as VTK's reader leaves them";
  return volume;
}

Volume readSlc(const std::filesystem::path& path) { return decodeSlc(readFileBytes(path), path.string()); }

}  // namespace fathom
