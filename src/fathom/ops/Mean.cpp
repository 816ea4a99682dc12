#include "fathom/ops/Mean.h"

#include "fathom/ops/LinePass.h"

namespace fathom {

const OperationInfo& MeanFilter::describe() {
  static const OperationInfo info{
      "mean",
      OperationKind::Neighborhood,
      "average of the size x size x size neighborhood (box filter)",
      {ParamSpec{.name = "size", .type = ParamType::Integer, .defaultValue = 3.0, .minimum = 1, .maximum = 31,
                 .oddOnly = true, .unit = "voxels", .help = "edge length of the cube averaged"}}};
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
    };
  };
  if (finishRow)
    detail::separablePasses(input, output, radius(), kernelFor, finishRow);
  else
    detail::separablePasses(input, output, radius(), kernelFor);
}

}  // namespace fathom
