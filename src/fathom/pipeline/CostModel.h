#pragma once
// Hybrid evaluation's automatic grouping (docs/evaluation.md, "The cost model").
//
// Integrated evaluation computes, for each step, the part of its output that the requested part of
// the final output depends on: the touched fraction f grown by the halo of every later step. One
// brick of the output needs a (B + 2R)^3 block of step i's output, R the sum of the radii of the
// steps after i, so step i costs about f * h_i of a full pass, h_i = prod over axes of
// min(n, B + 2R) / min(n, B) (an upper bound: neighbouring bricks share their halos). Brick
// bookkeeping and the copies into halo buffers make an integrated voxel cost `overhead` times a
// reconstructed one. Materializing step i costs one full pass, once; so steps 0..i are worth
// materializing when overhead * f * h_i >= 1. h_i never grows with i, so the steps worth it form
// a leading group: the model materializes the longest such prefix.
#include <vector>

#include "fathom/volume/Box.h"

namespace fathom {

struct CostStep {
  Index3 radius;
  bool pointwise = false;
};

struct CostModel {
  double overhead = 1.3;  // measured by bench_engine (integrated / reconstructed time per voxel)

  // Halo factor h_i of step `index` (see above).
  double haloFactor(const std::vector<CostStep>& steps, size_t index, Index3 dims, int brickSize) const;
  // How many leading steps to materialize (0: none, steps.size(): everything, i.e. reconstruct)
  // when a fraction `touched` of the final output will be read.
  size_t materializedPrefix(const std::vector<CostStep>& steps, Index3 dims, int brickSize, double touched) const;
};

}  // namespace fathom
