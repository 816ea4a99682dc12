#include "fathom/pipeline/LazyField.h"

#include <cmath>
#include <cstring>
#include <limits>

#include "fathom/core/Memory.h"
#include "fathom/core/Parallel.h"
#include "fathom/pipeline/Evaluation.h"

namespace fathom {

LazyField::LazyField(std::shared_ptr<const Evaluation> evaluation)
    : evaluation_(std::move(evaluation)), brickSize_(evaluation_->engine()->brickSize()) {
  const Index3 dims = evaluation_->grid().dims;
  brickCounts_ = {(dims.x + brickSize_ - 1) / brickSize_, (dims.y + brickSize_ - 1) / brickSize_,
                  (dims.z + brickSize_ - 1) / brickSize_};
  checkAllocation(uint64_t(dims.product()) * sizeof(float), "the evaluated field");
  valueCount_ = size_t(dims.product());
  values_ = makeLargeBuffer(valueCount_);
  const int64_t count = brickCounts_.product();
  computed_ = std::make_unique<std::atomic<bool>[]>(size_t(count));
  for (int64_t index = 0; index < count; ++index) computed_[size_t(index)].store(false);
  locks_ = std::make_unique<std::mutex[]>(size_t(count));
}

const Grid& LazyField::grid() const { return evaluation_->grid(); }

Box LazyField::brickBox(Index3 brick) const {
  const int64_t size = brickSize_;
  return Box{{brick.x * size, brick.y * size, brick.z * size},
             {(brick.x + 1) * size, (brick.y + 1) * size, (brick.z + 1) * size}}
      .intersected(grid().bounds());
}

bool LazyField::isComputed(Index3 brick) const {
  if (brick.x < 0 || brick.y < 0 || brick.z < 0 || brick.x >= brickCounts_.x || brick.y >= brickCounts_.y ||
      brick.z >= brickCounts_.z)
    return false;
  return computed_[size_t(brickIndex(brick))].load(std::memory_order_acquire);
}

void LazyField::ensure(const Box& requested, const Box& likely) {
  const Box region = requested.intersected(grid().bounds());
  if (region.empty()) return;
  const int64_t size = brickSize_;
  std::vector<Index3> missing;
  Box hint = likely.intersected(grid().bounds());
  for (int64_t z = region.lower.z / size; z <= (region.upper.z - 1) / size; ++z)
    for (int64_t y = region.lower.y / size; y <= (region.upper.y - 1) / size; ++y)
      for (int64_t x = region.lower.x / size; x <= (region.upper.x - 1) / size; ++x)
        if (!computed_[size_t(brickIndex({x, y, z}))].load(std::memory_order_acquire)) {
          missing.push_back({x, y, z});
          Box box = brickBox({x, y, z});
          hint = hint.empty() ? box
                              : Box{{std::min(hint.lower.x, box.lower.x), std::min(hint.lower.y, box.lower.y),
                                     std::min(hint.lower.z, box.lower.z)},
                                    {std::max(hint.upper.x, box.upper.x), std::max(hint.upper.y, box.upper.y),
                                     std::max(hint.upper.z, box.upper.z)}};
        }
  if (missing.empty()) return;
  const Box bounds = grid().bounds();
  parallelFor(0, int64_t(missing.size()), 1, [&](int64_t begin, int64_t end) {
    std::vector<float> brickValues;
    for (int64_t index = begin; index < end; ++index) {
      const Index3 brick = missing[size_t(index)];
      const size_t slot = size_t(brickIndex(brick));
      if (computed_[slot].load(std::memory_order_acquire)) continue;
      std::lock_guard lock(locks_[slot]);
      if (computed_[slot].load(std::memory_order_relaxed)) continue;
      const Box box = brickBox(brick);
      brickValues.resize(size_t(box.voxelCount()));
      // Isolated (core/Parallel.h): this thread holds the brick's lock while it waits inside the work.
      runIsolated([&] { evaluation_->evaluate(box, brickValues, hint); });
      const int64_t row = box.size().x;
      for (int64_t z = box.lower.z; z < box.upper.z; ++z)
        for (int64_t y = box.lower.y; y < box.upper.y; ++y)
          std::memcpy(values_.get() + bounds.offset({box.lower.x, y, z}), brickValues.data() + box.offset({box.lower.x, y, z}),
                      size_t(row) * sizeof(float));
      bricksComputed_.fetch_add(1, std::memory_order_relaxed);
      computed_[slot].store(true, std::memory_order_release);
    }
  });
}

bool LazyField::bound(const Box& region, float& minimum, float& maximum) const {
  ValueBound result;
  if (!evaluation_->bound(region, result)) return false;
  // Rounded outwards to float.
  minimum = std::nextafter(float(result.low), -std::numeric_limits<float>::infinity());
  maximum = std::nextafter(float(result.high), std::numeric_limits<float>::infinity());
  return std::isfinite(minimum) && std::isfinite(maximum);
}

}  // namespace fathom
