#pragma once
#include <cstdint>
#include <vector>

#include "fathom/ops/Operation.h"

namespace fathom {

// Median of the size³ neighborhood (size 3, 5 or 7): removes shot noise without blurring edges.
// Computed by a selection network (Batcher's odd-even merge sort on the next power of two, padded
// with ±infinity that are folded away, pruned to the comparators the median depends on) applied
// to 16 neighboring voxels along x at once, so every compare-exchange is one vector min and max.
class Median final : public Operation {
 public:
  static const OperationInfo& describe();
  Median(ParamSet params, const SourceInfo& source);

  const OperationInfo& info() const override { return describe(); }
  Index3 radius() const override { return {size_ / 2, size_ / 2, size_ / 2}; }
  void compute(const ConstBlock& input, const Block& output) const override;
  ValueBound outputBound(ValueBound input) const override { return input; }  // an order statistic

  // Compare-exchanges the network performs per 16 voxels (for the benchmark's record).
  size_t comparatorCount() const { return network_.size(); }

 private:
  struct CompareExchange {
    uint16_t low, high;  // after it: low = min, high = max of the two slots
  };
  template <int Groups>
  void computeGroups(const ConstBlock& input, const Block& output) const;
  int size_;
  std::vector<CompareExchange> network_;
  std::vector<uint32_t> pairs_;  // network_ flattened: low, high, low, high, ...
  int medianSlot_ = 0;
};

}  // namespace fathom
