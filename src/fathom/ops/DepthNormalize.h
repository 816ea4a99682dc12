#pragma once
#include <vector>

#include "fathom/ops/Operation.h"

namespace fathom {

// Evens out intensity drift along z (photobleaching, absorption with depth): each z-slice's low
// and high percentiles p_lo(z), p_hi(z), averaged over `smoothing` neighboring slices, are mapped
// onto the volume's typical ones, P_lo and P_hi (the medians over z of the smoothed percentiles):
//   v' = P_lo + (v - p_lo(z)) * (P_hi - P_lo) / (p_hi(z) - p_lo(z))
// (a slice without spread, p_hi = p_lo, is only shifted). Percentiles as numpy's default
// ('linear': between the two nearest order statistics) over the slice's finite values. So one
// iso-value fits again from the top of a confocal stack to the bottom. The engine calls prepare()
// with the whole input once; radius 0.
class DepthNormalize final : public Operation {
 public:
  static const OperationInfo& describe();
  DepthNormalize(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  bool needsWholeInput() const override { return true; }
  void prepare(const ConstBlock& wholeInput) override;
  void compute(const ConstBlock& input, const Block& output) const override;

  // After prepare(): v' = v * scale(z) + offset(z).
  double scale(int64_t z) const { return scale_[size_t(z)]; }
  double offset(int64_t z) const { return offset_[size_t(z)]; }

 private:
  double low_, high_;
  int smoothing_;
  std::vector<double> scale_, offset_;
  bool prepared_ = false;
};

}  // namespace fathom
