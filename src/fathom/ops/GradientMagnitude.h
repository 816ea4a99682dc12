#pragma once
#include "fathom/ops/Operation.h"

namespace fathom {

// Sobel gradient magnitude sqrt(gx² + gy² + gz²), each g the separable 3D Sobel kernel
// [-1,0,1] along its axis and [1,2,1] along the two others, divided by 32 so that a ramp of slope
// s per voxel gives s. The scale of the boundaries it finds is chosen with a gaussian before it.
class GradientMagnitude final : public Operation {
 public:
  static const OperationInfo& describe();
  GradientMagnitude(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return {1, 1, 1}; }
  void compute(const ConstBlock& input, const Block& output) const override;
  // Each Sobel component (positive weights summing to 16, over 32) is at most half the input's
  // spread, so the magnitude is at most sqrt(3)/2 of it.
  ValueBound outputBound(ValueBound input) const override { return {0.0, 0.8660254037844387 * (input.high - input.low)}; }
};

}  // namespace fathom
