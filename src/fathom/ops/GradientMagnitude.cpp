#include "fathom/ops/GradientMagnitude.h"

#include <algorithm>
#include <cmath>
#include <utility>

#if defined(__AVX512F__) || defined(__FMA__)
#include <immintrin.h>
#endif

#include "fathom/core/Parallel.h"
#include "fathom/ops/Lanes.h"
#include "fathom/ops/Scratch.h"

namespace fathom {

const OperationInfo& GradientMagnitude::describe() {
  static const OperationInfo info{"gradient_magnitude",
                                  OperationKind::Neighborhood,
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

// x² + y² + z², rounded the same way everywhere. Left to contract `x * x + y * y + z * z` into
// multiply-adds itself, GCC chose differently at different call sites of the same loop, and a
// brick's voxels then differed from the whole volume's in the last bit.
inline Lanes sumOfSquares(Lanes x, Lanes y, Lanes z) {
#if defined(__AVX512F__)
  return _mm512_fmadd_ps(z, z, _mm512_fmadd_ps(y, y, _mm512_mul_ps(x, x)));
#elif defined(__FMA__)
  using Half = float __attribute__((vector_size(lanes * sizeof(float) / 2)));
  auto halves = [](Lanes value) {
    return std::pair<Half, Half>{__builtin_shufflevector(value, value, 0, 1, 2, 3, 4, 5, 6, 7),
                                 __builtin_shufflevector(value, value, 8, 9, 10, 11, 12, 13, 14, 15)};
  };
  auto half = [](Half x, Half y, Half z) -> Half {
    return _mm256_fmadd_ps(z, z, _mm256_fmadd_ps(y, y, _mm256_mul_ps(x, x)));
  };
  const auto [xLow, xHigh] = halves(x);
  const auto [yLow, yHigh] = halves(y);
  const auto [zLow, zHigh] = halves(z);
  const Half low = half(xLow, yLow, zLow), high = half(xHigh, yHigh, zHigh);
  return __builtin_shufflevector(low, high, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
#else
  return x * x + y * y + z * z;  // no multiply-add instruction to contract into
#endif
}

// Every lane `value`, -0 included (`Lanes{} + value` would make it +0).
inline Lanes broadcast(float value) {
  Lanes result;
  for (int64_t lane = 0; lane < lanes; ++lane) result[lane] = value;
  return result;
}

// One chunk of an input row's z kernels: [1,2,1] and [-1,0,1] along z.
struct ZFiltered {
  Lanes smooth, derive;
};

// A ring slot holds one input row's z kernels chunk by chunk, each chunk's [1,2,1] followed by its
// [-1,0,1], so that one pointer reaches both: with them in separate rows the y/x loop needed more
// pointers than there are registers, and GCC spilled them. After the row's chunks comes one
// more, every lane the row's last voxel: reading past the row's end then gives clamp to edge
// along x with no special case.
inline ZFiltered loadFiltered(const float* slot, int64_t chunk) {
  return {loadLanes(slot + 2 * chunk * lanes), loadLanes(slot + (2 * chunk + 1) * lanes)};
}
inline void storeFiltered(float* slot, int64_t chunk, ZFiltered filtered) {
  detail::storeLanes(slot + 2 * chunk * lanes, filtered.smooth);
  detail::storeLanes(slot + (2 * chunk + 1) * lanes, filtered.derive);
}

// The z kernels of one input row into its ring slot, chunk by chunk.
struct ZPass {
  const float *below, *here, *above;
  float* slot;
  int64_t width, chunks;

  static ZFiltered filter(Lanes lower, Lanes middle, Lanes upper) {
    return {lower + 2 * middle + upper, upper - lower};
  }
  // A chunk wholly inside the row.
  ZFiltered interior(int64_t chunk) const {
    const int64_t i = chunk * lanes;
    const ZFiltered result = filter(loadLanes(below + i), loadLanes(here + i), loadLanes(above + i));
    storeFiltered(slot, chunk, result);
    return result;
  }
  // The row's last chunk, which may end past the row (those lanes take its last voxel), and the
  // padding chunk after it.
  ZFiltered last() const {
    const int64_t i = (chunks - 1) * lanes;
    ZFiltered result;
    if (i + lanes <= width) {
      result = interior(chunks - 1);
    } else {
      float lower[lanes], middle[lanes], upper[lanes];
      for (int64_t lane = 0; lane < lanes; ++lane) {
        const int64_t x = std::min(i + lane, width - 1);
        lower[lane] = below[x], middle[lane] = here[x], upper[lane] = above[x];
      }
      result = filter(loadLanes(lower), loadLanes(middle), loadLanes(upper));
      storeFiltered(slot, chunks - 1, result);
    }
    const int64_t lastLane = width - 1 - i;
    storeFiltered(slot, chunks, {broadcast(result.smooth[lastLane]), broadcast(result.derive[lastLane])});
    return result;
  }
  void whole() const {
    for (int64_t chunk = 0; chunk + 1 < chunks; ++chunk) interior(chunk);
    last();
  }
};

// The y kernels of one chunk: [1,2,1] of the z-smoothed rows, [-1,0,1] of them, [1,2,1] of the
// z derivatives.
struct YFiltered {
  Lanes smoothSmooth, deriveSmooth, smoothDerive;
};

// One output row from the ring slots of its south, here and north input rows. With `fresh` the
// north row's z pass runs here, chunk by chunk, rather than in a loop of its own before: its
// loads then wait on memory while the y and x kernels compute, where the two loops one after
// the other took the sum of their times. Not inlined: inside compute's loops GCC ran short of
// registers for its pointers and spilled them, 1.3 times slower.
template <bool fresh>
__attribute__((noinline)) void filterRow(const float* south, const float* here, const ZPass north, float* target,
                                         int64_t width, int64_t xShift) {
  const int64_t chunks = north.chunks;
  auto northChunk = [&](int64_t chunk, bool isLast) {
    if constexpr (fresh) return isLast ? north.last() : north.interior(chunk);
    return loadFiltered(north.slot, chunk);
  };
  // The north chunk is computed before south and here are loaded: where the input has one row,
  // all three are that row's slot.
  auto yFilter = [&](int64_t chunk, ZFiltered n) {
    const ZFiltered s = loadFiltered(south, chunk), h = loadFiltered(here, chunk);
    return YFiltered{s.smooth + 2 * h.smooth + n.smooth, n.smooth - s.smooth, s.derive + 2 * h.derive + n.derive};
  };
  YFiltered centre = yFilter(0, northChunk(0, chunks == 1));
  // Clamp to edge at the row's start: only lane 15 of "before" is read, as voxel -1.
  YFiltered before{broadcast(centre.smoothSmooth[0]), broadcast(centre.deriveSmooth[0]),
                   broadcast(centre.smoothDerive[0])};
  for (int64_t chunk = 0; chunk < chunks; ++chunk) {
    // One loop body for the interior, the last and the padding chunk: with a body for each, GCC
    // kept the loop's state on the stack.
    const int64_t nextChunk = chunk + 1;
    const YFiltered after = yFilter(nextChunk, nextChunk < chunks ? northChunk(nextChunk, nextChunk + 1 == chunks)
                                                                  : loadFiltered(north.slot, nextChunk));
    const Lanes gx = rightNeighbors(centre.smoothSmooth, after.smoothSmooth) -
                     leftNeighbors(before.smoothSmooth, centre.smoothSmooth);
    const Lanes gy = leftNeighbors(before.deriveSmooth, centre.deriveSmooth) + 2 * centre.deriveSmooth +
                     rightNeighbors(centre.deriveSmooth, after.deriveSmooth);
    const Lanes gz = leftNeighbors(before.smoothDerive, centre.smoothDerive) + 2 * centre.smoothDerive +
                     rightNeighbors(centre.smoothDerive, after.smoothDerive);
    const Lanes magnitude = squareRoot(sumOfSquares(gx, gy, gz)) * (1.0f / 32.0f);
    // Input voxel chunk * lanes + lane is output voxel chunk * lanes + lane - xShift.
    detail::storeVectorWithin(target, chunk * lanes - xShift, width, magnitude);
    before = centre, centre = after;
  }
}
}  // namespace

void GradientMagnitude::compute(const ConstBlock& input, const Block& output) const {
  const Box& in = input.box;
  const Box& out = output.box;
  const int64_t inWidth = in.size().x;
  const int64_t width = out.size().x;
  const int64_t xShift = out.lower.x - in.lower.x;  // 0 or 1
  const int64_t chunks = (inWidth + lanes - 1) / lanes;
  const int64_t slotSize = 2 * (chunks + 1) * lanes;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    // The z kernels of three input rows, the south, here and north neighbors of an output row,
    // stay in a ring in the first-level cache.
    float* ring = detail::scratch(detail::ScratchSlot::Ring, size_t(3 * slotSize));
    for (int64_t z = z0; z < z1; ++z) {
      const int64_t zBelow = std::max(z - 1, in.lower.z), zAbove = std::min(z + 1, in.upper.z - 1);
      auto slotOf = [&](int64_t y) { return ring + (y - in.lower.y) % 3 * slotSize; };
      auto zPassOf = [&](int64_t y) {
        return ZPass{&input.at(in.lower.x, y, zBelow),
                     &input.at(in.lower.x, y, z),
                     &input.at(in.lower.x, y, zAbove),
                     slotOf(y),
                     inWidth,
                     chunks};
      };
      auto clampRow = [&](int64_t row) { return std::clamp(row, in.lower.y, in.upper.y - 1); };
      int64_t next = clampRow(out.lower.y - 1);  // the next input row the z pass has not done yet
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        const int64_t northRow = clampRow(y + 1);
        for (; next < northRow; ++next) zPassOf(next).whole();
        const float *south = slotOf(clampRow(y - 1)), *here = slotOf(y);
        float* target = &output.at(out.lower.x, y, z);
        if (next == northRow) {
          filterRow<true>(south, here, zPassOf(northRow), target, width, xShift);
          ++next;
        } else {
          filterRow<false>(south, here, zPassOf(northRow), target, width, xShift);
        }
      }
    }
  });
}

}  // namespace fathom
