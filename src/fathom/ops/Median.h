#pragma once
#include "fathom/ops/Operation.h"

namespace fathom {

// Median of the size³ neighborhood (size 3, 5 or 7): removes shot noise without blurring edges.
class Median final : public Operation {
 public:
  static const OperationInfo& describe();
  Median(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return {size_ / 2, size_ / 2, size_ / 2}; }
  void compute(const ConstBlock& input, const Block& output) const override;

 private:
  int size_;
};

}  // namespace fathom
