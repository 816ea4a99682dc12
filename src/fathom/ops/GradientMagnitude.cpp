#include "fathom/ops/GradientMagnitude.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fathom/core/Parallel.h"
#include "fathom/ops/Scratch.h"

namespace fathom {

const OperationInfo& GradientMagnitude::describe() {
  static const OperationInfo info{"gradient_magnitude", OperationKind::Neighborhood,
                                  "Sobel gradient magnitude, scaled so that a ramp of slope s gives s",
                                  {}};
  return info;
}

GradientMagnitude::GradientMagnitude(ParamSet params, const SourceInfo&) { params_ = std::move(params); }

void GradientMagnitude::compute(const ConstBlock& input, const Block& output) const {
  const Box& in = input.box;
  const Box& out = output.box;
  const int64_t inWidth = in.size().x;
  const int64_t width = out.size().x;
  const int64_t xShift = out.lower.x - in.lower.x;  // 0 or 1
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    // Per row: a = [1,2,1] and b = [-1,0,1] along z, kept for three rows in a ring (so everything
    // a row needs stays in the first-level cache, where whole planes did not); then the y kernels,
    // then the x kernels on rows padded by one clamped voxel at each end.
    float* ring = detail::scratch(detail::ScratchSlot::Ring, size_t(6 * inWidth));
    float* rowSmoothY = detail::scratch(detail::ScratchSlot::Row, size_t(inWidth + 2));
    float* rowDeriveY = detail::scratch(detail::ScratchSlot::RowB, size_t(inWidth + 2));
    float* rowSmoothYb = detail::scratch(detail::ScratchSlot::RowC, size_t(inWidth + 2));
    for (int64_t z = z0; z < z1; ++z) {
      const int64_t zBelow = std::max(z - 1, in.lower.z), zAbove = std::min(z + 1, in.upper.z - 1);
      // Ring slot of input row y: a at ring + slot * inWidth, b three slots further.
      auto slotOf = [&](int64_t y) { return (y - in.lower.y) % 3; };
      auto zPass = [&](int64_t y) {
        const float* below = &input.at(in.lower.x, y, zBelow);
        const float* here = &input.at(in.lower.x, y, z);
        const float* above = &input.at(in.lower.x, y, zAbove);
        float* a = ring + slotOf(y) * inWidth;
        float* b = ring + (3 + slotOf(y)) * inWidth;
#pragma GCC ivdep  // the ring never overlaps the input
        for (int64_t i = 0; i < inWidth; ++i) {
          a[i] = below[i] + 2 * here[i] + above[i];
          b[i] = above[i] - below[i];
        }
      };
      auto clampRow = [&](int64_t row) { return std::clamp(row, in.lower.y, in.upper.y - 1); };
      int64_t next = clampRow(out.lower.y - 1);  // the next input row the z pass has not done yet
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        for (const int64_t last = clampRow(y + 1); next <= last; ++next) zPass(next);
        const int64_t south = clampRow(y - 1), north = clampRow(y + 1);
        const float *aSouth = ring + slotOf(south) * inWidth, *aHere = ring + slotOf(y) * inWidth,
                    *aNorth = ring + slotOf(north) * inWidth;
        const float *bSouth = ring + (3 + slotOf(south)) * inWidth, *bHere = ring + (3 + slotOf(y)) * inWidth,
                    *bNorth = ring + (3 + slotOf(north)) * inWidth;
        float* sa = rowSmoothY + 1;
        float* da = rowDeriveY + 1;
        float* sb = rowSmoothYb + 1;
#pragma GCC ivdep
        for (int64_t i = 0; i < inWidth; ++i) {
          sa[i] = aSouth[i] + 2 * aHere[i] + aNorth[i];
          da[i] = aNorth[i] - aSouth[i];
          sb[i] = bSouth[i] + 2 * bHere[i] + bNorth[i];
        }
        // Clamp to edge along x: the padding repeats the first and last input voxel.
        sa[-1] = sa[0], da[-1] = da[0], sb[-1] = sb[0];
        sa[inWidth] = sa[inWidth - 1], da[inWidth] = da[inWidth - 1], sb[inWidth] = sb[inWidth - 1];
        float* target = &output.at(out.lower.x, y, z);
        const float *saX = sa + xShift, *daX = da + xShift, *sbX = sb + xShift;
#pragma GCC ivdep
        for (int64_t i = 0; i < width; ++i) {
          float gx = saX[i + 1] - saX[i - 1];
          float gy = daX[i - 1] + 2 * daX[i] + daX[i + 1];
          float gz = sbX[i - 1] + 2 * sbX[i] + sbX[i + 1];
          target[i] = std::sqrt(gx * gx + gy * gy + gz * gz) * (1.0f / 32.0f);
        }
      }
    }
  });
}

}  // namespace fathom
