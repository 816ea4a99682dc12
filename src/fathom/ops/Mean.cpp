#include "fathom/ops/Mean.h"

#include <algorithm>

#include "fathom/ops/LinePass.h"

namespace fathom {
namespace {
// The sums run in double, tap after tap in the same order for every size. A fixed tap count keeps
// each sum in a register (one load per tap and voxel, one store per voxel); any other size goes
// through a chunk of sums in memory.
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
  auto kernelFor = [&](int) {
    return [taps, reciprocal](const float* const* tapRows, float* out, int64_t width) {
      switch (taps) {
        case 3: return meanRow<3>(tapRows, out, width, reciprocal);
        case 5: return meanRow<5>(tapRows, out, width, reciprocal);
        default: return meanRowAnySize(tapRows, taps, out, width, reciprocal);
      }
    };
  };
  if (finishRow)
    detail::separablePasses(input, output, radius(), kernelFor, finishRow);
  else
    detail::separablePasses(input, output, radius(), kernelFor);
}

}  // namespace fathom
