#pragma once
#include "fathom/ops/TableOperation.h"

namespace fathom {

// Piecewise-linear intensity modification through control points [[in, out], ...], constant
// outside the first and last point (the paper's intensity table, Fig. 2).
class IntensityMap final : public TableOperation {
 public:
  static const OperationInfo& describe();
  IntensityMap(ParamSet params, const SourceInfo& source);
  const OperationInfo& info() const override { return describe(); }
};

}  // namespace fathom
