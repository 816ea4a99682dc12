#pragma once
// 16 voxels along x in one register (GCC vector extension), for the kernels that write their
// vector code by hand: median's sorting networks, diffusion, gradient magnitude. Every voxel of a
// row then goes through one code path (an auto-vectorized loop's scalar remainder may contract
// multiply-adds differently from its body, and bricks must equal the whole volume bit for bit),
// and the compiler need not prove that slots of a plain array never alias. Internal to ops/.
#include <cstring>

namespace fathom::detail {

constexpr int lanes = 16;
using Lanes = float __attribute__((vector_size(lanes * sizeof(float))));

inline Lanes loadLanes(const float* source) {
  Lanes value;
  std::memcpy(&value, source, sizeof value);
  return value;
}

// Through a vector type that may alias floats (memcpy would be a store to char, which may alias
// anything, and make the compiler reload every captured variable after it).
inline void storeLanes(float* target, Lanes value) {
  using Unaligned = float __attribute__((vector_size(lanes * sizeof(float)), aligned(alignof(float))));
  *reinterpret_cast<Unaligned*>(target) = value;
}

}  // namespace fathom::detail
