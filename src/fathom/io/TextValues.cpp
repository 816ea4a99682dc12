#include "fathom/io/TextValues.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "fathom/core/Error.h"
#include "fathom/core/Memory.h"

namespace fathom {
namespace {

template <class T>
void storeClamped(uint8_t* target, double value) {
  T stored;
  if constexpr (std::is_integral_v<T>) {
    if (std::isnan(value)) value = 0;
    value = std::clamp(std::round(value), double(std::numeric_limits<T>::lowest()), double(std::numeric_limits<T>::max()));
    stored = T(value);
  } else {
    stored = T(value);
  }
  std::memcpy(target, &stored, sizeof(T));
}

void storeAs(VoxelType type, uint8_t* target, double value) {
  switch (type) {
    case VoxelType::U8: return storeClamped<uint8_t>(target, value);
    case VoxelType::I8: return storeClamped<int8_t>(target, value);
    case VoxelType::U16: return storeClamped<uint16_t>(target, value);
    case VoxelType::I16: return storeClamped<int16_t>(target, value);
    case VoxelType::U32: return storeClamped<uint32_t>(target, value);
    case VoxelType::I32: return storeClamped<int32_t>(target, value);
    case VoxelType::F32: return storeClamped<float>(target, value);
    case VoxelType::F64: return storeClamped<double>(target, value);
  }
}

bool isSeparator(char c) { return std::isspace(static_cast<unsigned char>(c)) || c == ','; }

}  // namespace

std::vector<uint8_t> decodeAsciiValues(std::span<const uint8_t> text, VoxelType type, uint64_t count,
                                       const std::string& file) {
  size_t voxelBytes = bytesPerVoxel(type);
  // Each value needs at least two characters (a digit and a separator), which bounds the
  // allocation by the text's own size.
  if (count > text.size() / 2 + 1)
    throw InputError(file + ": truncated: expected " + std::to_string(count) + " text values, the data is too short");
  uint64_t bytes = checkedProduct({count, uint64_t(voxelBytes)}, file);
  checkAllocation(bytes, file);
  std::vector<uint8_t> output(static_cast<size_t>(bytes));
  const char* cursor = reinterpret_cast<const char*>(text.data());
  const char* end = cursor + text.size();
  for (uint64_t index = 0; index < count; ++index) {
    while (cursor < end && isSeparator(*cursor)) ++cursor;
    if (cursor >= end)
      throw InputError(file + ": truncated: expected " + std::to_string(count) + " text values, found " +
                       std::to_string(index));
    const char* start = cursor;
    while (cursor < end && !isSeparator(*cursor)) ++cursor;
    double value = 0;
    const char* number = start;
    if (*number == '+') ++number;
    auto [stop, error] = std::from_chars(number, cursor, value);
    if (error != std::errc() || stop != cursor) {
      std::string word(start, std::min<size_t>(size_t(cursor - start), 40));
      std::string lower = word;
      for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
      if (lower == "nan") value = std::numeric_limits<double>::quiet_NaN();
      else if (lower == "inf" || lower == "infinity") value = std::numeric_limits<double>::infinity();
      else if (lower == "-inf" || lower == "-infinity") value = -std::numeric_limits<double>::infinity();
      else throw InputError(file + ": text value '" + word + "' is not a number");
    }
    storeAs(type, output.data() + index * voxelBytes, value);
  }
  return output;
}

std::vector<uint8_t> decodeHexText(std::span<const uint8_t> text, uint64_t bytes, const std::string& file) {
  auto truncated = [&] { return InputError(file + ": truncated: expected " + std::to_string(bytes) + " hex-encoded bytes"); };
  if (bytes > text.size() / 2) throw truncated();
  std::vector<uint8_t> output(static_cast<size_t>(bytes));
  size_t position = 0;
  auto nextNibble = [&]() -> int {
    while (position < text.size() && std::isspace(text[position])) ++position;
    if (position >= text.size()) throw truncated();
    uint8_t c = text[position++];
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    throw InputError(file + ": invalid character in hex-encoded data");
  };
  for (uint64_t index = 0; index < bytes; ++index) {
    int high = nextNibble();
    int low = nextNibble();
    output[size_t(index)] = uint8_t(high * 16 + low);
  }
  return output;
}

}  // namespace fathom
