#pragma once
#include "fathom/ops/TableOperation.h"

namespace fathom {

// Histogram equalization: T(v) = min + (max - min) * CDF(v), with min, max and the histogram (bins
// equal bins over [min, max]) of this step's whole input. CDF(center of bin i) is the fraction of
// voxels in bins 0..i, linearly interpolated between bin centers and constant outside them.
// The engine calls prepare() with the whole input once; after that this is a plain table.
class Equalize final : public TableOperation {
 public:
  static const OperationInfo& describe();
  Equalize(ParamSet params, const SourceInfo& source);
  const OperationInfo& info() const override { return describe(); }
  bool needsWholeInput() const override { return true; }
  void prepare(const ConstBlock& wholeInput) override;
  void compute(const ConstBlock& input, const Block& output) const override;

 private:
  int bins_;
  bool prepared_ = false;
};

}  // namespace fathom
