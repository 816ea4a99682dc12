#include "fathom/ops/Mean.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#ifdef __AVX512F__
#include <immintrin.h>
#endif

#include "fathom/core/Parallel.h"
#include "fathom/ops/Lanes.h"
#include "fathom/ops/LinePass.h"
#include "fathom/ops/Scratch.h"

namespace fathom {
namespace {
// The sums run in double, tap after tap in the same order for every size. A fixed tap count keeps
// each sum in a register (one load per tap and voxel, one store per voxel); any other size goes
// through a chunk of sums in memory. Size 3 has passes of its own (meanOfThreeCubed).
template <int Taps>
void meanRow(const float* const* tapRows, float* __restrict out, int64_t width, double reciprocal) {
  const float* rows[Taps];
  for (int d = 0; d < Taps; ++d) rows[d] = tapRows[d];
#pragma GCC ivdep  // the output row is never one of the tap rows
  for (int64_t i = 0; i < width; ++i) {
    double sum = rows[0][i];
    for (int d = 1; d < Taps; ++d) sum += rows[d][i];
    out[i] = float(sum * reciprocal);
  }
}

void meanRowAnySize(const float* const* tapRows, int64_t taps, float* out, int64_t width, double reciprocal) {
  constexpr int64_t chunk = 64;
  double sums[chunk];
  for (int64_t start = 0; start < width; start += chunk) {
    const int64_t count = std::min(chunk, width - start);
    for (int64_t i = 0; i < count; ++i) sums[i] = tapRows[0][start + i];
    for (int64_t d = 1; d < taps; ++d) {
      const float* row = tapRows[d] + start;
      for (int64_t i = 0; i < count; ++i) sums[i] += row[i];
    }
    for (int64_t i = 0; i < count; ++i) out[start + i] = float(sums[i] * reciprocal);
  }
}

// Size 3, the common case, has passes of its own, built around what bounds them: conversions
// between float and double (8 values per instruction, at two thirds of an addition's rate on the
// machines measured, bench/bench_cpu.cpp) and first-level cache traffic. The arithmetic stays
// meanRow's in every pass (double sums in tap order, one multiplication, rounding to float
// between passes), so the bits are the generic passes' bits (and scipy's).
// - With AVX-512, each pass rounds its results to float without leaving double (SplitRounding),
//   so only the z pass's inputs and the x pass's results are converted: 4 conversions per 8
//   voxels where float rows take 10.
// - The z pass keeps its rows as doubles in a ring of three; the y and x passes run on
//   registers, a lane's x neighbors shuffled in from the chunks on either side (as in
//   GradientMagnitude), so the y pass's rows are never stored and reloaded.
using Doubles = double __attribute__((vector_size(8 * sizeof(double))));
using Floats = float __attribute__((vector_size(8 * sizeof(float))));
constexpr int64_t doubleLanes = 8;
using detail::loadVector;
using detail::storeVector;

// GCC 12 turns __builtin_convertvector of 8 values into two half-width conversions and a
// shuffle; the intrinsics are one instruction each (the zero-masked narrowing because GCC 12's
// unmasked one warns about its own uninitialized variable).
inline Doubles widened(const float* source) {
#ifdef __AVX512F__
  return Doubles(_mm512_cvtps_pd(_mm256_loadu_ps(source)));
#else
  Floats value;
  std::memcpy(&value, source, sizeof value);
  return __builtin_convertvector(value, Doubles);
#endif
}
inline Floats narrowed(Doubles value) {
#ifdef __AVX512F__
  return Floats(_mm512_maskz_cvtpd_ps(__mmask8(0xff), __m512d(value)));
#else
  return __builtin_convertvector(value, Floats);
#endif
}

// Rounding to float by conversions: float and back. Exact for every value, so nothing is unsafe,
// and unscaled: the factors are the reciprocal in every pass.
struct ConversionRounding {
  static constexpr double scale = 1;
  static Doubles round(Doubles x) { return __builtin_convertvector(narrowed(x), Doubles); }
  static double round(double x) { return double(float(x)); }
  static uint32_t unsafe(Doubles) { return 0; }
  static bool unsafe(double) { return false; }
};

#ifdef __AVX512F__
// Rounding to float inside double (Veltkamp's splitting): x * (2^29 + 1) rounded, minus its
// difference from x, keeps the top 24 of 53 bits, rounded to nearest with ties to even, exactly
// as a conversion to float does for any normal value. It does not for float subnormals (it
// keeps 24 bits where a float keeps fewer) or infinities (it gives NaN). So the first two passes
// carry their values scaled by 2^-896, which takes the float range's lower end to the double
// range's: a value a conversion would make subnormal is then a double subnormal, found by one
// classification (unsafe), as are infinities and NaN. A task in which any turns up is computed
// again by conversions. Scaling by a power of two is exact, the scale is undone in the x pass's
// factor, and the product is written x * 2^29 + x (the first term exact) so that contracting it
// into a fused multiply-add changes nothing.
struct SplitRounding {
  static constexpr double scale = 0x1p-896;
  static Doubles round(Doubles x) {
    const Doubles split = x * 0x1p29 + x;
    return split - (split - x);
  }
  static double round(double x) {
    const double split = x * 0x1p29 + x;
    return split - (split - x);
  }
  // Subnormal, infinite or NaN lanes: 0x01 quiet NaN, 0x08/0x10 infinities, 0x20 subnormal,
  // 0x80 signaling NaN.
  static uint32_t unsafe(Doubles x) { return _mm512_fpclass_pd_mask(__m512d(x), 0x01 | 0x08 | 0x10 | 0x20 | 0x80); }
  static bool unsafe(double x) { return x != 0 && !std::isnormal(x); }
};
#endif

// One row of the z pass into a ring row of ringWidth doubles, rounded to float and multiplied by
// the rounding's scale; the values past the row repeat its last one (clamp to edge along x, and
// an in-bounds chunk after the last). Returns nonzero if a value was unsafe to round.
template <class Rounding>
uint32_t zPassRow(const float* below, const float* here, const float* above, double* ringRow, int64_t width,
                  int64_t ringWidth, double factor) {
  uint32_t unsafe = 0;
  int64_t i = 0;
  for (; i + doubleLanes <= width; i += doubleLanes) {
    const Doubles mean = (widened(below + i) + widened(here + i) + widened(above + i)) * factor;
    unsafe |= Rounding::unsafe(mean);
    storeVector(ringRow + i, Rounding::round(mean));
  }
  for (; i < width; ++i) {
    const double mean = (double(below[i]) + double(here[i]) + double(above[i])) * factor;
    unsafe |= Rounding::unsafe(mean);
    ringRow[i] = Rounding::round(mean);
  }
  std::fill(ringRow + width, ringRow + ringWidth, ringRow[width - 1]);
  return unsafe;
}

// The y and x passes of one output row from three ring rows; ring x i is output x i - xShift.
// Returns nonzero if a y-pass value was unsafe to round.
template <class Rounding>
uint32_t yxPassRow(const double* south, const double* middle, const double* north, int64_t chunks, int64_t xShift,
                   float* target, int64_t width, double yFactor, double xFactor) {
  uint32_t unsafe = 0;
  auto yMean = [&](int64_t chunk) {
    const int64_t i = chunk * doubleLanes;
    const Doubles mean =
        (loadVector<Doubles>(south + i) + loadVector<Doubles>(middle + i) + loadVector<Doubles>(north + i)) * yFactor;
    unsafe |= Rounding::unsafe(mean);
    return Rounding::round(mean);
  };
  Doubles here = yMean(0);
  // Clamp to edge at the row's start: only lane 7 is read. A shuffle, not 0 + here[0], which
  // would turn -0 into +0.
  Doubles before = __builtin_shufflevector(here, here, 0, 0, 0, 0, 0, 0, 0, 0);
  for (int64_t chunk = 0; chunk < chunks; ++chunk) {
    const Doubles after = yMean(chunk + 1);
    const Doubles left = __builtin_shufflevector(before, here, 7, 8, 9, 10, 11, 12, 13, 14);
    const Doubles right = __builtin_shufflevector(here, after, 1, 2, 3, 4, 5, 6, 7, 8);
    const Floats mean = narrowed((left + here + right) * xFactor);
    detail::storeVectorWithin(target, chunk * doubleLanes - xShift, width, mean);
    before = here, here = after;
  }
  return unsafe;
}

// Output slices [z0, z1) of mean 3; false if a value was unsafe to round (SplitRounding only).
// Its ring is scratch (Scratch.h): the caller is a leaf task.
template <class Rounding, class FinishRow>
bool meanOfThreeSlices(const ConstBlock& input, const Block& output, int64_t z0, int64_t z1, double reciprocal,
                       const FinishRow& finishRow) {
  const Box& in = input.box;
  const Box& out = output.box;
  const int64_t inWidth = in.size().x, width = out.size().x;
  const int64_t xShift = out.lower.x - in.lower.x;  // 0 or 1
  const int64_t chunks = (inWidth + doubleLanes - 1) / doubleLanes;
  const int64_t ringWidth = (chunks + 1) * doubleLanes;
  double* ring = detail::scratch<double>(detail::ScratchSlot::Ring, size_t(3 * ringWidth));
  auto slot = [&](int64_t y) { return ring + ((y - in.lower.y) % 3) * ringWidth; };
  auto clampRow = [&](int64_t row) { return std::clamp(row, in.lower.y, in.upper.y - 1); };
  const double zFactor = reciprocal * Rounding::scale, yFactor = reciprocal, xFactor = reciprocal / Rounding::scale;
  uint32_t unsafe = 0;
  for (int64_t z = z0; z < z1; ++z) {
    const int64_t zBelow = std::max(z - 1, in.lower.z), zAbove = std::min(z + 1, in.upper.z - 1);
    int64_t next = clampRow(out.lower.y - 1);  // the next input row the z pass has not done yet
    for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
      for (const int64_t last = clampRow(y + 1); next <= last; ++next) {
        // The row two ahead in the new slice: the hardware prefetcher alone leaves the pass
        // waiting for it.
        const float* ahead = &input.at(in.lower.x, std::min(next + 2, in.upper.y - 1), zAbove);
        for (int64_t i = 0; i < inWidth; i += 16) __builtin_prefetch(ahead + i);
        unsafe |= zPassRow<Rounding>(&input.at(in.lower.x, next, zBelow), &input.at(in.lower.x, next, z),
                                     &input.at(in.lower.x, next, zAbove), slot(next), inWidth, ringWidth, zFactor);
      }
      float* target = &output.at(out.lower.x, y, z);
      unsafe |= yxPassRow<Rounding>(slot(clampRow(y - 1)), slot(y), slot(clampRow(y + 1)), chunks, xShift, target,
                                    width, yFactor, xFactor);
      if (unsafe) return false;  // before finishRow sees a row that may be wrong
      finishRow(y, z, target, width);
    }
  }
  return true;
}

template <class FinishRow>
void meanOfThreeCubed(const ConstBlock& input, const Block& output, double reciprocal, const FinishRow& finishRow) {
  if (output.box.empty()) return;
  parallelFor(output.box.lower.z, output.box.upper.z, 1, [&](int64_t z0, int64_t z1) {
#ifdef __AVX512F__
    if (meanOfThreeSlices<SplitRounding>(input, output, z0, z1, reciprocal, finishRow)) return;
#endif
    meanOfThreeSlices<ConversionRounding>(input, output, z0, z1, reciprocal, finishRow);
  });
}
}  // namespace

const OperationInfo& MeanFilter::describe() {
  static const OperationInfo info{
      "mean",
      OperationKind::Neighborhood,
      "average of the size x size x size neighborhood (box filter)",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 1, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .voxelLength = true, .help = "edge length of the cube averaged"}}};
  return info;
}

MeanFilter::MeanFilter(ParamSet params, const SourceInfo&) : size_(params.integer("size")) {
  params_ = std::move(params);
}

Index3 MeanFilter::radius() const {
  int64_t half = size_ / 2;
  return {half, half, half};
}

void MeanFilter::compute(const ConstBlock& input, const Block& output) const {
  compute(input, output, RowFinish{});
}

void MeanFilter::compute(const ConstBlock& input, const Block& output, const RowFinish& finishRow) const {
  const int64_t taps = size_;
  // A multiplication by the reciprocal, not a division: the double quotient differs by at most
  // one double ulp, which survives the rounding to float about once in 2^29 voxels, and a vector
  // of double divisions is the slowest instruction of the pass.
  const double reciprocal = 1.0 / double(size_);
  if (taps == 3) {
    if (finishRow) meanOfThreeCubed(input, output, reciprocal, finishRow);
    else meanOfThreeCubed(input, output, reciprocal, [](int64_t, int64_t, float*, int64_t) {});
    return;
  }
  auto kernelFor = [&](int) {
    return [taps, reciprocal](const float* const* tapRows, float* out, int64_t width) {
      if (taps == 5) return meanRow<5>(tapRows, out, width, reciprocal);
      meanRowAnySize(tapRows, taps, out, width, reciprocal);
    };
  };
  if (finishRow)
    detail::separablePasses(input, output, radius(), kernelFor, finishRow);
  else
    detail::separablePasses(input, output, radius(), kernelFor);
}

}  // namespace fathom
