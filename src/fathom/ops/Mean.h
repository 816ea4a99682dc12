#pragma once
#include <cstdint>
#include <functional>

#include "fathom/ops/Operation.h"

namespace fathom {

// Box average over a size³ cube, separable: three 1D averages (sums in double, each pass rounded
// to float, as scipy.ndimage.uniform_filter does).
class MeanFilter final : public Operation {
 public:
  static const OperationInfo& describe();
  MeanFilter(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override;
  void compute(const ConstBlock& input, const Block& output) const override;
  // The same, with finishRow(y, z, row, width) run on each output row as soon as it is averaged,
  // while it is still in cache (unsharp folds its combining pass in there). It may run on a row
  // again, on the row averaged again, when a part of the volume starts over (size 3 does so on
  // meeting float subnormals, infinities or NaN), so it must depend on nothing but the row.
  using RowFinish = std::function<void(int64_t y, int64_t z, float* row, int64_t width)>;
  void compute(const ConstBlock& input, const Block& output, const RowFinish& finishRow) const;
  ValueBound outputBound(ValueBound input) const override { return input; }  // an average

 private:
  int size_;
};

}  // namespace fathom
