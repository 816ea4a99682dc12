#pragma once
// Four lanes of floats or ints (GCC/Clang vector extensions: SSE, AVX or NEON), for the three axes
// of a position at once; the fourth lane is unused.
#include <cstdint>

namespace fathom::raycast {

typedef float Vec4f __attribute__((vector_size(16)));
typedef int32_t Vec4i __attribute__((vector_size(16)));

}  // namespace fathom::raycast
