#include "fathom/ops/Mean.h"

#include <algorithm>

#include "fathom/core/Parallel.h"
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

// Size 3, the common case, converting fewer values to double than the generic passes (once per
// tap): the z pass writes its rows rounded to float into a ring of float rows (half the bytes
// of double ones: these passes are bound by first-level cache traffic as much as by arithmetic,
// 1.07x); the y pass converts each of them once and writes its row, rounded to float, as doubles
// for the x pass, which reads them without converting. The arithmetic is meanRow's in every
// pass (double sums in tap order, one multiplication, rounding to float between passes), so the
// bits are those of the generic passes. Its rows are scratch (Scratch.h): this body is a leaf
// task.
template <class FinishRow>
void meanOfThreeCubed(const ConstBlock& input, const Block& output, double reciprocal, const FinishRow& finishRow) {
  const Box& in = input.box;
  const Box& out = output.box;
  if (out.empty()) return;
  const int64_t inWidth = in.size().x, width = out.size().x;
  parallelFor(out.lower.z, out.upper.z, 1, [&](int64_t z0, int64_t z1) {
    float* ring = detail::scratch<float>(detail::ScratchSlot::Ring, size_t(3 * inWidth));
    double* padded = detail::scratch<double>(detail::ScratchSlot::Row, size_t(width + 2));
    auto slot = [&](int64_t y) { return ring + ((y - in.lower.y) % 3) * inWidth; };
    auto clampRow = [&](int64_t row) { return std::clamp(row, in.lower.y, in.upper.y - 1); };
    // Input x of padded[i] is out.lower.x - 1 + i, clamped to the input row.
    const int64_t start = out.lower.x - 1 - in.lower.x;
    const int64_t inside0 = std::clamp<int64_t>(-start, 0, width + 2);
    const int64_t inside1 = std::clamp<int64_t>(inWidth - start, inside0, width + 2);
    for (int64_t z = z0; z < z1; ++z) {
      const float* taps[3];
      int64_t next = clampRow(out.lower.y - 1);  // the next input row the z pass has not done yet
      for (int64_t y = out.lower.y; y < out.upper.y; ++y) {
        for (const int64_t last = clampRow(y + 1); next <= last; ++next) {
          for (int64_t d = 0; d < 3; ++d) taps[d] = &input.at(in.lower.x, next, std::clamp(z + d - 1, in.lower.z, in.upper.z - 1));
          float* row = slot(next);
          const float *below = taps[0], *here = taps[1], *above = taps[2];
#pragma GCC ivdep
          for (int64_t i = 0; i < inWidth; ++i)
            row[i] = float((double(below[i]) + double(here[i]) + double(above[i])) * reciprocal);
        }
        const float *south = slot(clampRow(y - 1)), *middle = slot(y), *north = slot(clampRow(y + 1));
        double* inside = padded + inside0;
        const int64_t first = start + inside0;
#pragma GCC ivdep
        for (int64_t i = 0; i < inside1 - inside0; ++i)
          inside[i] = double(float((double(south[first + i]) + double(middle[first + i]) + double(north[first + i])) * reciprocal));
        std::fill(padded, padded + inside0, padded[inside0]);
        std::fill(padded + inside1, padded + width + 2, padded[inside1 - 1]);
        float* target = &output.at(out.lower.x, y, z);
#pragma GCC ivdep
        for (int64_t i = 0; i < width; ++i) target[i] = float((padded[i] + padded[i + 1] + padded[i + 2]) * reciprocal);
        finishRow(y, z, target, width);
      }
    }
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
