#include "fathom/pipeline/CostModel.h"

#include <algorithm>
#include <cmath>

namespace fathom {

double CostModel::touchedFraction(const std::vector<CostStep>& steps, size_t index, Index3 dims, double touched) const {
  Index3 downstream{0, 0, 0};
  for (size_t later = index + 1; later < steps.size(); ++later) downstream = downstream + steps[later].radius;
  const double edge = std::cbrt(std::clamp(touched, 0.0, 1.0));
  double fraction = std::clamp(touched, 0.0, 1.0);
  for (int axis = 0; axis < 3; ++axis) {
    double length = std::max(1.0, edge * double(dims[axis]));
    double grown = std::min(double(dims[axis]), length + 2.0 * double(downstream[axis]));
    fraction *= grown / length;
  }
  return std::min(1.0, fraction);
}

size_t CostModel::materializedPrefix(const std::vector<CostStep>& steps, Index3 dims, int brickSize,
                                     double touched) const {
  size_t prefix = 0;
  for (size_t index = 0; index < steps.size(); ++index) {
    if (steps[index].pointwise) continue;  // costs nothing either way; goes with its neighbours
    if (overhead * touchedFraction(steps, index, dims, touched) >= 1.0) prefix = index + 1;
  }
  // Pointwise steps after the prefix are folded into the reads of the next stage; a chain that is
  // all pointwise is never worth a full pass of its own.
  return prefix;
}

}  // namespace fathom
