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

}  // namespace fathom::detail
