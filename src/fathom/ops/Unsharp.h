#pragma once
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

 private:
  float k_;
  MeanFilter mean_;
};

}  // namespace fathom
