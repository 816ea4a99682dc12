#include "fathom/ops/GradientMagnitude.h"

#include <algorithm>
#include <cmath>

#ifdef __AVX512F__
#include <immintrin.h>
#endif

#include "fathom/core/Parallel.h"
#include "fathom/ops/Lanes.h"
#include "fathom/ops/Scratch.h"

namespace fathom {

const OperationInfo& GradientMagnitude::describe() {
  static const OperationInfo info{"gradient_magnitude", OperationKind::Neighborhood,
                                  "Sobel gradient magnitude, scaled so that a ramp of slope s gives s",
                                  {}};
  return info;
}

GradientMagnitude::GradientMagnitude(ParamSet params, const SourceInfo&) { params_ = std::move(params); }

namespace {
// The y and x kernels run on registers (Lanes.h): the x neighbors of a lane come from shuffling
// the chunks on either side, so the three y-filtered rows are never stored and reloaded (that
// pass was bound by loads and stores).
using detail::Lanes;
using detail::lanes;
using detail::loadLanes;

// Each lane's left and right neighbor along x, given the chunks before and after.
inline Lanes leftNeighbors(Lanes before, Lanes here) {
  return __builtin_shufflevector(before, here, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30);
}
inline Lanes rightNeighbors(Lanes here, Lanes after) {
  return __builtin_shufflevector(here, after, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16);
}

inline Lanes squareRoot(Lanes value) {
#ifdef __AVX512F__
  return _mm512_sqrt_ps(value);
#else
  for (int64_t lane = 0; lane < lanes; ++lane) value[lane] = std::sqrt(value[lane]);
  return value;
#endif
}

// The y kernels of one chunk: [1,2,1] of the z-smoothed rows, [-1,0,1] of them, [1,2,1] of the
// z derivatives.
struct YFiltered {
  Lanes smoothSmooth, deriveSmooth, smoothDerive;
};
}  // namespace

void GradientMagnitude::compute(const ConstBlock& input, const Block& output) const {
  const Box& in = input.box;
  const Box& out = output.box;
  const int64_t inWidth = in.size().x;
  const int64_t width = out.size().x;
  const int64_t xShift = out.lower.x - in.lower.x;  // 0 or 1
  const int64_t chunks = (inWidth + lanes - 1) / lanes;
  // Ring rows hold every chunk plus one more, padded with the row's last voxel: reading past the
  // row's end then gives clamp to edge along x with no special case, and the last chunk's "after"
  // neighbor is in bounds.
  const int64_t ringWidth = (chunks + 1) * lanes;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    // Per input row: a = [1,2,1] and b = [-1,0,1] along z, kept for three rows in a ring (so
    // everything a row needs stays in the first-level cache).
    float* ring = detail::scratch(detail::ScratchSlot::Ring, size_t(6 * ringWidth));
    for (int64_t z = z0; z < z1; ++z) {
      const int64_t zBelow = std::max(z - 1, in.lower.z), zAbove = std::min(z + 1, in.upper.z - 1);
      // Ring slot of input row y: a at ring + slot * ringWidth, b three slots further.
      auto slotOf = [&](int64_t y) { return (y - in.lower.y) % 3; };
      auto zPass = [&](int64_t y) {
        const float* below = &input.at(in.lower.x, y, zBelow);
        const float* here = &input.at(in.lower.x, y, z);
        const float* above = &input.at(in.lower.x, y, zAbove);
        float* a = ring + slotOf(y) * ringWidth;
        float* b = ring + (3 + slotOf(y)) * ringWidth;
#pragma GCC ivdep  // the ring never overlaps the input
        for (int64_t i = 0; i < inWidth; ++i) {
          a[i] = below[i] + 2 * here[i] + above[i];
          b[i] = above[i] - below[i];
        }
        std::fill(a + inWidth, a + ringWidth, a[inWidth - 1]);
        std::fill(b + inWidth, b + ringWidth, b[inWidth - 1]);
      };
      auto clampRow = [&](int64_t row) { return std::clamp(row, in.lower.y, in.upper.y - 1); };
      int64_t next = clampRow(out.lower.y - 1);  // the next input row the z pass has not done yet
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        for (const int64_t last = clampRow(y + 1); next <= last; ++next) zPass(next);
        const int64_t south = clampRow(y - 1), north = clampRow(y + 1);
        const float *aSouth = ring + slotOf(south) * ringWidth, *aHere = ring + slotOf(y) * ringWidth,
                    *aNorth = ring + slotOf(north) * ringWidth;
        const float *bSouth = ring + (3 + slotOf(south)) * ringWidth, *bHere = ring + (3 + slotOf(y)) * ringWidth,
                    *bNorth = ring + (3 + slotOf(north)) * ringWidth;
        auto yFilter = [&](int64_t chunk) {
          const int64_t i = chunk * lanes;
          const Lanes south = loadLanes(aSouth + i), here = loadLanes(aHere + i), north = loadLanes(aNorth + i);
          const Lanes bS = loadLanes(bSouth + i), bH = loadLanes(bHere + i), bN = loadLanes(bNorth + i);
          return YFiltered{south + 2 * here + north, north - south, bS + 2 * bH + bN};
        };
        float* target = &output.at(out.lower.x, y, z);
        YFiltered here = yFilter(0);
        // Clamp to edge at the row's start: only lane 15 of "before" is read, as voxel -1.
        YFiltered before{Lanes{} + here.smoothSmooth[0], Lanes{} + here.deriveSmooth[0],
                         Lanes{} + here.smoothDerive[0]};
        for (int64_t chunk = 0; chunk < chunks; ++chunk) {
          const YFiltered after = yFilter(chunk + 1);
          const Lanes gx = rightNeighbors(here.smoothSmooth, after.smoothSmooth) -
                           leftNeighbors(before.smoothSmooth, here.smoothSmooth);
          const Lanes gy = leftNeighbors(before.deriveSmooth, here.deriveSmooth) + 2 * here.deriveSmooth +
                           rightNeighbors(here.deriveSmooth, after.deriveSmooth);
          const Lanes gz = leftNeighbors(before.smoothDerive, here.smoothDerive) + 2 * here.smoothDerive +
                           rightNeighbors(here.smoothDerive, after.smoothDerive);
          const Lanes magnitude = squareRoot(gx * gx + gy * gy + gz * gz) * (1.0f / 32.0f);
          // Input voxel chunk * lanes + lane is output voxel chunk * lanes + lane - xShift.
          const int64_t first = chunk * lanes - xShift;
          if (first >= 0 && first + lanes <= width) {
            detail::storeLanes(target + first, magnitude);
          } else {
            for (int64_t lane = 0; lane < lanes; ++lane)
              if (first + lane >= 0 && first + lane < width) target[first + lane] = magnitude[lane];
          }
          before = here, here = after;
        }
      }
    }
  });
}

}  // namespace fathom
