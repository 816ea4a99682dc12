#pragma once
#include "fathom/ops/TableOperation.h"

namespace fathom {

// Keeps values inside [low, high] and replaces the others by the source volume's minimum.
class Threshold final : public TableOperation {
 public:
  static const OperationInfo& describe();
  Threshold(ParamSet params, const SourceInfo& source);
  const OperationInfo& info() const override { return describe(); }
  float mapValue(float value) const override { return value >= low_ && value <= high_ ? value : background_; }
  void compute(const ConstBlock& input, const Block& output) const override;

 private:
  double low_, high_;
  float background_;
};

}  // namespace fathom
