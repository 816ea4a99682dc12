#pragma once
#include <array>
#include <vector>

#include "fathom/ops/Operation.h"

namespace fathom {

// Gaussian smoothing: the sampled Gaussian exp(-d²/2σ²) for |d| <= ceil(4σ), normalized to sum
// 1, applied separably along x, y and z. Sigma in voxels, or in spacing units with physical=true.
class Gaussian final : public Operation {
 public:
  static const OperationInfo& describe();
  Gaussian(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return radius_; }
  void compute(const ConstBlock& input, const Block& output) const override;
  ValueBound outputBound(ValueBound input) const override { return input; }  // normalized non-negative weights

  // Sigma per axis in voxels, after the physical conversion.
  std::array<double, 3> sigmaVoxels() const { return sigma_; }

 private:
  std::array<double, 3> sigma_;
  Index3 radius_;
  std::array<std::vector<float>, 3> weights_;  // 2r+1 taps per axis
};

}  // namespace fathom
