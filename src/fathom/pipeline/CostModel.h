#pragma once
// Hybrid evaluation's automatic grouping (docs/evaluation.md, "The cost model").
//
// A request reads a fraction f of the final output, here taken as a cube of edge L_a = f^(1/3) n_a
// per axis. Integrated evaluation computes, of step i, exactly that region grown by R (the sum of
// the radii of the steps after i): a fraction t_i = min(1, f * prod_a min(n_a, L_a + 2R_a) / L_a)
// of a full pass, each voxel costing `overhead` times a reconstructed one (brick bookkeeping and
// halo copies, against better cache locality). Materializing steps 0..i costs one full pass,
// once, and is worth it when overhead * t_i >= 1. t_i never grows with i, so the steps worth it
// form a leading group: the model materializes the longest such prefix.
#include <vector>

#include "fathom/volume/Box.h"

namespace fathom {

struct CostStep {
  Index3 radius;
  bool pointwise = false;
};

struct CostModel {
  // Integrated / reconstructed time per voxel: bench_engine measured 0.81-0.89 (256^3, median ->
  // gaussian -> laplacian_sharpen, docs/evaluation.md): integrated evaluation is the cheaper one.
  double overhead = 0.85;

  // t_i of step `index` (see above) for a request of fraction `touched`.
  double touchedFraction(const std::vector<CostStep>& steps, size_t index, Index3 dims, double touched) const;
  // How many leading steps to materialize (0: none, steps.size(): everything, i.e. reconstruct)
  // when a fraction `touched` of the final output will be read.
  size_t materializedPrefix(const std::vector<CostStep>& steps, Index3 dims, int brickSize, double touched) const;
};

}  // namespace fathom
