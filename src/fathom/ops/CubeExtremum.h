#pragma once
// The separable running extremum that dilate (max) and erode (min) share: the extremum over a
// cube is the extremum along x of the extremum along y of the extremum along z, exactly.
#include <cstdint>

#include "fathom/ops/LinePass.h"

namespace fathom::detail {

template <class Pick>
void cubeExtremum(const ConstBlock& input, const Block& output, Index3 radius, int64_t taps, Pick pick) {
  separablePasses(input, output, radius, [&](int) {
    return [taps, pick](const float* const* tapRows, float* out, int64_t width) {
      for (int64_t i = 0; i < width; ++i) out[i] = tapRows[0][i];
      for (int64_t d = 1; d < taps; ++d) {
        const float* row = tapRows[d];
        for (int64_t i = 0; i < width; ++i) out[i] = pick(out[i], row[i]);
      }
    };
  });
}

}  // namespace fathom::detail
