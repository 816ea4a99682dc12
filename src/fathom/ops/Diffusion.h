#pragma once
#include "fathom/ops/Operation.h"

namespace fathom {

// Perona–Malik anisotropic diffusion, explicit scheme:
//   I <- I + dt · Σ_6 neighbors g(|I_n - I|) · (I_n - I),  g(s) = exp(-(s/K)²) or 1/(1 + (s/K)²).
// Each iteration reaches one voxel further, so radius() = iterations and a brick computed from its
// grown input equals the same voxels computed whole.
class Diffusion final : public Operation {
 public:
  static const OperationInfo& describe();
  Diffusion(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return {iterations_, iterations_, iterations_}; }
  void compute(const ConstBlock& input, const Block& output) const override;
  ValueBound outputBound(ValueBound input) const override { return input; }  // each explicit step (dt <= 1/7) a convex combination of neighbors

 private:
  template <bool Exponential>
  void run(const ConstBlock& input, const Block& output) const;
  int iterations_;
  float dt_;
  float inverseConductanceSquared_;
  bool exponential_;
};

}  // namespace fathom
