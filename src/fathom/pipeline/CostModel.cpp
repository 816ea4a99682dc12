#include "fathom/pipeline/CostModel.h"

#include <algorithm>

namespace fathom {

double CostModel::haloFactor(const std::vector<CostStep>& steps, size_t index, Index3 dims, int brickSize) const {
  Index3 downstream{0, 0, 0};
  for (size_t later = index + 1; later < steps.size(); ++later) downstream = downstream + steps[later].radius;
  double factor = 1;
  for (int axis = 0; axis < 3; ++axis) {
    double brick = double(std::min<int64_t>(dims[axis], brickSize));
    double grown = double(std::min<int64_t>(dims[axis], brickSize + 2 * downstream[axis]));
    factor *= grown / std::max(1.0, brick);
  }
  return factor;
}

size_t CostModel::materializedPrefix(const std::vector<CostStep>& steps, Index3 dims, int brickSize,
                                     double touched) const {
  size_t prefix = 0;
  for (size_t index = 0; index < steps.size(); ++index) {
    if (steps[index].pointwise) continue;  // costs nothing either way; goes with its neighbours
    if (overhead * touched * haloFactor(steps, index, dims, brickSize) >= 1.0) prefix = index + 1;
  }
  // Pointwise steps after the prefix are folded into the reads of the next stage; a chain that is
  // all pointwise is never worth a full pass of its own.
  return prefix;
}

}  // namespace fathom
