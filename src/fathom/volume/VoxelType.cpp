#include "fathom/volume/VoxelType.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "fathom/core/Error.h"

namespace fathom {

std::string_view toString(VoxelType type) {
  switch (type) {
    case VoxelType::U8: return "u8";
    case VoxelType::I8: return "i8";
    case VoxelType::U16: return "u16";
    case VoxelType::I16: return "i16";
    case VoxelType::U32: return "u32";
    case VoxelType::I32: return "i32";
    case VoxelType::F32: return "f32";
    case VoxelType::F64: return "f64";
  }
  return "?";
}

VoxelType voxelTypeFromString(std::string_view name) {
  struct Alias {
    std::string_view name;
    VoxelType type;
  };
  static constexpr std::array<Alias, 16> aliases{{
      {"u8", VoxelType::U8},   {"uint8", VoxelType::U8},    {"i8", VoxelType::I8},
      {"int8", VoxelType::I8}, {"u16", VoxelType::U16},     {"uint16", VoxelType::U16},
      {"i16", VoxelType::I16}, {"int16", VoxelType::I16},   {"u32", VoxelType::U32},
      {"uint32", VoxelType::U32}, {"i32", VoxelType::I32},  {"int32", VoxelType::I32},
      {"f32", VoxelType::F32}, {"float32", VoxelType::F32}, {"f64", VoxelType::F64},
      {"float64", VoxelType::F64},
  }};
  for (const auto& alias : aliases)
    if (alias.name == name) return alias.type;
  throw ParameterError("unknown voxel type '" + std::string(name) +
                       "' (expected u8, i8, u16, i16, u32, i32, f32 or f64)");
}

size_t bytesPerVoxel(VoxelType type) {
  switch (type) {
    case VoxelType::U8:
    case VoxelType::I8: return 1;
    case VoxelType::U16:
    case VoxelType::I16: return 2;
    case VoxelType::U32:
    case VoxelType::I32:
    case VoxelType::F32: return 4;
    case VoxelType::F64: return 8;
  }
  return 0;
}

bool isFloatingPoint(VoxelType type) { return type == VoxelType::F32 || type == VoxelType::F64; }

namespace {
template <class T>
void convertTyped(const void* source, size_t count, bool swap, float* target) {
  const auto* bytes = static_cast<const unsigned char*>(source);
  for (size_t index = 0; index < count; ++index) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes + index * sizeof(T), sizeof(T));
    if (swap) std::reverse(raw, raw + sizeof(T));
    T value;
    std::memcpy(&value, raw, sizeof(T));
    target[index] = static_cast<float>(value);
  }
}
}  // namespace

void convertToFloat(VoxelType type, const void* source, size_t count, bool bigEndian, float* target) {
  bool swap = bigEndian != hostIsBigEndian();
  switch (type) {
    case VoxelType::U8: return convertTyped<uint8_t>(source, count, false, target);
    case VoxelType::I8: return convertTyped<int8_t>(source, count, false, target);
    case VoxelType::U16: return convertTyped<uint16_t>(source, count, swap, target);
    case VoxelType::I16: return convertTyped<int16_t>(source, count, swap, target);
    case VoxelType::U32: return convertTyped<uint32_t>(source, count, swap, target);
    case VoxelType::I32: return convertTyped<int32_t>(source, count, swap, target);
    case VoxelType::F32: return convertTyped<float>(source, count, swap, target);
    case VoxelType::F64: return convertTyped<double>(source, count, swap, target);
  }
}

}  // namespace fathom
