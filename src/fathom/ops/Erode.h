#pragma once
#include "fathom/ops/Operation.h"

namespace fathom {

// Grey-scale erode: the minimum over a size³ cube, computed separably (exact for a cube).
class Erode final : public Operation {
 public:
  static const OperationInfo& describe();
  Erode(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return {size_ / 2, size_ / 2, size_ / 2}; }
  void compute(const ConstBlock& input, const Block& output) const override;
  ValueBound outputBound(ValueBound input) const override { return input; }  // a minimum

 private:
  int size_;
};

}  // namespace fathom
