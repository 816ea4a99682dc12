#pragma once
// 16 voxels along x in one register (GCC vector extension), for the kernels that write their
// vector code by hand: median's sorting networks, diffusion, gradient magnitude. Every voxel of a
// row then goes through one code path (an auto-vectorized loop's scalar remainder may contract
// multiply-adds differently from its body, and bricks must equal the whole volume bit for bit),
// and the compiler need not prove that slots of a plain array never alias. loadVector and
// storeVector move any other vector type too (mean 3's 8 doubles). Internal to ops/.
#include <cstdint>
#include <cstring>

namespace fathom::detail {

constexpr int lanes = 16;
using Lanes = float __attribute__((vector_size(lanes * sizeof(float))));

// Any GCC vector type from and to memory of its element type, unaligned. The store goes through
// a vector type that may alias its elements (memcpy would be a store to char, which may alias
// anything, and make the compiler reload every captured variable after it).
template <class Vector, class Element>
inline Vector loadVector(const Element* source) {
  Vector value;
  std::memcpy(&value, source, sizeof value);
  return value;
}
template <class Vector, class Element>
inline void storeVector(Element* target, Vector value) {
  typedef Vector Unaligned __attribute__((aligned(alignof(Element))));
  *reinterpret_cast<Unaligned*>(target) = value;
}

// Stores the lanes of `value` that land inside [target, target + width) when lane 0 lands at
// target + first: a whole vector where it fits, else lane by lane (a chunk over a row's start or
// end).
template <class Vector, class Element>
inline void storeVectorWithin(Element* target, int64_t first, int64_t width, Vector value) {
  constexpr int64_t count = sizeof(Vector) / sizeof(Element);
  if (first >= 0 && first + count <= width) {
    storeVector(target + first, value);
    return;
  }
  for (int64_t lane = 0; lane < count; ++lane)
    if (first + lane >= 0 && first + lane < width) target[first + lane] = value[lane];
}

inline Lanes loadLanes(const float* source) { return loadVector<Lanes>(source); }
inline void storeLanes(float* target, Lanes value) { storeVector(target, value); }

}  // namespace fathom::detail
