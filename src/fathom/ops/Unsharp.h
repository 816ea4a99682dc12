#pragma once
#include <algorithm>

#include "fathom/ops/Mean.h"

namespace fathom {

// Unsharp masking as in the paper: k·V + (1 - k)·mean_size(V); k < 1 smooths, k > 1 sharpens.
class Unsharp final : public Operation {
 public:
  static const OperationInfo& describe();
  Unsharp(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return mean_.radius(); }
  void compute(const ConstBlock& input, const Block& output) const override;
  // k V + (1 - k) mean, V and the mean anywhere in the input's bound.
  ValueBound outputBound(ValueBound input) const override {
    double k = k_;
    return {std::min(k * input.low, k * input.high) + std::min((1 - k) * input.low, (1 - k) * input.high),
            std::max(k * input.low, k * input.high) + std::max((1 - k) * input.low, (1 - k) * input.high)};
  }

 private:
  float k_;
  MeanFilter mean_;
};

}  // namespace fathom
