#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace fathom {

// The voxel type as the file stored it; processing always reads values as float32.
enum class VoxelType : uint8_t { U8, I8, U16, I16, U32, I32, F32, F64 };

std::string_view toString(VoxelType type);          // "u8", "i16", "f32", ...
VoxelType voxelTypeFromString(std::string_view name);  // accepts u8/uint8/uchar..., throws ParameterError
size_t bytesPerVoxel(VoxelType type);
bool isFloatingPoint(VoxelType type);

// Converts `count` stored values at `source` (in the file's byte order) to float.
void convertToFloat(VoxelType type, const void* source, size_t count, bool bigEndian, float* target);

// True on the machine running fathom.
constexpr bool hostIsBigEndian() {
  return false;  // x86-64 and arm64 Linux; a big-endian port would change this one line
}

}  // namespace fathom
