#pragma once
#include "fathom/ops/Operation.h"

namespace fathom {

// Laplacian sharpening V - c·∇²V, ∇² the 6-neighbor stencil Σ_axes V[i-1] - 2V[i] + V[i+1].
class LaplacianSharpen final : public Operation {
 public:
  static const OperationInfo& describe();
  LaplacianSharpen(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return {1, 1, 1}; }
  void compute(const ConstBlock& input, const Block& output) const override;
  // (1 + 6c) V - c * (sum of the six neighbors).
  ValueBound outputBound(ValueBound input) const override {
    double c = strength_;
    return {(1 + 6 * c) * input.low - 6 * c * input.high, (1 + 6 * c) * input.high - 6 * c * input.low};
  }

 private:
  float strength_;
};

}  // namespace fathom
