#pragma once
// What all evaluations of one volume share: the volume, the brick cache, the materialized
// (reconstructed) volumes, operations prepared from their whole input (equalize), and the
// per-step counters. Evaluations are snapshots built from it (Evaluation.h); a Session owns one
// Engine. Every method is thread-safe.
#include <functional>
#include <map>
#include <memory>
#include <mutex>

#include "fathom/core/BufferPool.h"
#include "fathom/ops/Operation.h"
#include "fathom/pipeline/BrickCache.h"
#include "fathom/pipeline/StepCounters.h"
#include "fathom/volume/Volume.h"

namespace fathom {

struct EngineOptions {
  uint64_t memoryBudget = 0;  // bytes for caches and materialized volumes; 0 = defaultMemoryBudget()
  int brickSize = 32;         // edge of the cached bricks (a power of two)
  // Whole-volume results (reconstructed groups) whose last user let go, kept to be written over
  // by the next ones (BufferPool); outside the budget, so 0 unless volumes are small.
  size_t recycledVolumes = 0;
};

class Engine {
 public:
  Engine(std::shared_ptr<const Volume> volume, EngineOptions options = {});

  const Volume& volume() const { return *volume_; }
  const std::shared_ptr<const Volume>& volumePointer() const { return volume_; }
  const Grid& grid() const { return volume_->grid(); }
  int brickSize() const { return brickSize_; }
  uint64_t memoryBudget() const { return cache_.budget(); }
  void setMemoryBudget(uint64_t bytes);
  BrickCache& cache() { return cache_; }

  // Value range of a source channel (computed once), for the operations' SourceInfo.
  SourceInfo sourceInfo(int channel);
  // Gives channel `channel` the value range of another volume it stands for (a coarser level
  // keeps the full volume's), before any chain is built on it.
  void setSourceRange(int channel, double min, double max);

  // A conservative value range of source channel `channel` over `box`, from the ranges of 8^3
  // cells made once per channel; false where a cell holds a non-finite value.
  bool sourceBound(int channel, const Box& box, ValueBound& bound);

  // Counters of the step with chain key `key` (created on first use).
  std::shared_ptr<StepCounters> counters(uint64_t key);
  std::shared_ptr<StepCounters> findCounters(uint64_t key) const;

  // A materialized volume of the step with chain key `key`, or null.
  std::shared_ptr<const std::vector<float>> findMaterialized(uint64_t key);
  // Keeps `values` for `key`; drops least-recently-used materialized volumes nobody holds while
  // they take more than half the budget.
  void storeMaterialized(uint64_t key, std::shared_ptr<const std::vector<float>> values);
  uint64_t materializedBytes() const;

  // The operation of chain key `key` prepared from its whole input: `make` runs once per key (a
  // second caller waits), the result is kept for later evaluations.
  OperationPtr prepared(uint64_t key, const std::function<OperationPtr()>& make);

  // Where whole-volume results come from: the recycled ones first (EngineOptions).
  BufferPool& volumeBuffers() { return *buffers_; }

 private:
  std::shared_ptr<const Volume> volume_;
  int brickSize_;
  std::shared_ptr<BufferPool> buffers_;
  BrickCache cache_;

  mutable std::mutex mutex_;  // guards the maps below (never held while computing)
  std::map<int, SourceInfo> sources_;
  struct SourceCells {
    std::once_flag once;
    Index3 counts;
    std::vector<float> minimum, maximum;  // per 8^3 cell; NaN: the cell holds a non-finite value
  };
  std::map<int, std::shared_ptr<SourceCells>> sourceCells_;
  std::map<uint64_t, std::shared_ptr<StepCounters>> counters_;
  struct Materialized {
    std::shared_ptr<const std::vector<float>> values;
    uint64_t lastUse = 0;
  };
  std::map<uint64_t, Materialized> materialized_;
  uint64_t clock_ = 0;
  struct Prepared {
    std::once_flag once;
    OperationPtr op;
  };
  std::map<uint64_t, std::shared_ptr<Prepared>> prepared_;
};

}  // namespace fathom
