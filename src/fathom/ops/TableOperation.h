#pragma once
// The common shape of the pointwise operations (intensity_map, window, threshold, equalize): the
// operation is its IntensityTable, applied value by value.
#include "fathom/ops/Operation.h"

namespace fathom {

class TableOperation : public Operation {
 public:
  bool isPointwise() const override { return true; }
  float mapValue(float value) const override { return table_.apply(value); }
  IntensityTable intensityTable() const override { return table_; }
  // input.box == output.box (radius 0).
  void compute(const ConstBlock& input, const Block& output) const override;

 protected:
  IntensityTable table_;
};

}  // namespace fathom
