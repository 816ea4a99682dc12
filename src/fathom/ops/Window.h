#pragma once
#include "fathom/ops/TableOperation.h"

namespace fathom {

// The classic window: [low, high] is stretched linearly onto the source volume's value range,
// values below low map to its minimum and above high to its maximum.
class Window final : public TableOperation {
 public:
  static const OperationInfo& describe();
  Window(ParamSet params, const SourceInfo& source);
  const OperationInfo& info() const override { return describe(); }
};

}  // namespace fathom
