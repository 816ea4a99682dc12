#pragma once
// The field of an integrated (or hybrid) evaluation: a dense float volume over the grid that is
// filled brick by brick, on demand.
//
//   auto field = session.field(channel);   // or evaluation->field()
//   field->ensure(box);                    // computes the missing bricks of `box`, in parallel
//   float v = field->values()[grid.index(x, y, z)];   // valid inside every ensured box
//
// ensure() is thread-safe: any number of threads may ensure overlapping boxes; each brick is
// computed exactly once (a per-brick mutex, taken only by threads that find it missing; computed
// bricks are recognized by an atomic flag without locking). Values of an ensured brick never
// change. If the session's transfer function is edited, ensure() on a field of the old chain
// throws CancelledError as soon as it would compute: ask the session for a new field.
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "fathom/pipeline/Field.h"

namespace fathom {

class Evaluation;

class LazyField final : public Field {
 public:
  explicit LazyField(std::shared_ptr<const Evaluation> evaluation);

  const Grid& grid() const override;
  int brickSize() const override { return brickSize_; }
  void ensure(const Box& region) override { ensure(region, region); }
  // Upstream steps are computed over `likely` as far as they are computed at all: a brick an
  // upstream step computes for `region` is computed whole when `likely` covers it.
  void ensure(const Box& region, const Box& likely) override;
  bool isComputed(Index3 brick) const override;
  std::span<const float> values() const override { return {values_.get(), valueCount_}; }
  bool bound(const Box& region, float& minimum, float& maximum) const override;

  // Bricks this field computed (each at most once).
  uint64_t bricksComputed() const { return bricksComputed_.load(); }
  Index3 brickCounts() const { return brickCounts_; }
  const std::shared_ptr<const Evaluation>& evaluation() const { return evaluation_; }

 private:
  int64_t brickIndex(Index3 brick) const { return (brick.z * brickCounts_.y + brick.y) * brickCounts_.x + brick.x; }
  Box brickBox(Index3 brick) const;

  std::shared_ptr<const Evaluation> evaluation_;
  int brickSize_;
  Index3 brickCounts_;
  // Not zeroed: only ensured bricks are ever read, and zeroing a volume-sized buffer on every edit
  // cost as much as computing a step.
  std::unique_ptr<float[]> values_;
  size_t valueCount_ = 0;
  std::unique_ptr<std::atomic<bool>[]> computed_;
  std::unique_ptr<std::mutex[]> locks_;
  std::atomic<uint64_t> bricksComputed_{0};
};

}  // namespace fathom
