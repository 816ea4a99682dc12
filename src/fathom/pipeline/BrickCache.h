#pragma once
// The engine's one cache: bricks of every step's output, keyed by (the step's chain key, brick
// index), under one memory budget, evicted least-recently-used.
//
// An entry covers one brick of the grid but may hold only part of it: `valid` is the box computed
// so far (integrated evaluation asks each step for exactly the region it needs, plus the caller's
// hint: a slice stays cheap, and a ray caster, which hints the whole volume, gets whole bricks).
// Entries are shared pointers: eviction only drops the cache's reference, a thread still copying
// from an entry keeps it alive. Their values live in BrickMemory's slabs. Thread safety: the map is split into shards with one mutex each (held only to find or
// insert), an entry's contents are guarded by its own shared_mutex, and a complete entry is read
// without any lock.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <unordered_map>
#include <vector>

#include "fathom/pipeline/BrickMemory.h"
#include "fathom/pipeline/StepCounters.h"
#include "fathom/volume/Box.h"

namespace fathom {

struct BrickKey {
  uint64_t stage = 0;  // hash of the step, its parameters and everything upstream
  Index3 brick;        // in brick units
  friend bool operator==(const BrickKey&, const BrickKey&) = default;
};

class BrickEntry {
 public:
  BrickEntry(Box box, std::shared_ptr<StepCounters> counters, std::shared_ptr<std::atomic<int64_t>> cacheBytes,
             std::shared_ptr<BrickMemory> memory);
  ~BrickEntry();
  BrickEntry(const BrickEntry&) = delete;
  BrickEntry& operator=(const BrickEntry&) = delete;

  const Box box;               // the brick, clipped to the grid
  float* const values;         // over `box`, x fastest; meaningful inside `valid`
  std::shared_mutex mutex;     // guards `valid` and writes to `values`
  Box valid;                   // computed part (empty at first)
  std::atomic<bool> complete{false};  // valid == box: values never change again, read without locking
  std::atomic<uint64_t> lastUse{0};

 private:
  std::shared_ptr<StepCounters> counters_;
  std::shared_ptr<std::atomic<int64_t>> cacheBytes_;
  std::shared_ptr<BrickMemory> memory_;  // outlives the cache while an entry is still in use
  int64_t bytes_;
};

class BrickCache {
 public:
  explicit BrickCache(uint64_t budgetBytes);
  ~BrickCache();

  // The entry for `key`, created (empty, not computed) when absent; may evict others to stay
  // under the budget. `box` and `counters` are used only when creating.
  std::shared_ptr<BrickEntry> acquire(const BrickKey& key, const Box& box, const std::shared_ptr<StepCounters>& counters);

  // Drops the cache's reference to `key` (a thread still using the entry keeps it alive).
  void erase(const BrickKey& key);

  uint64_t budget() const { return budget_; }
  void setBudget(uint64_t bytes);
  // Bytes of all live entries (including ones evicted but still in use by a thread).
  uint64_t bytesHeld() const { return uint64_t(std::max<int64_t>(0, bytes_->load())); }
  uint64_t entryCount() const;
  uint64_t evictions() const { return evictions_.load(); }
  void clear();

 private:
  struct KeyHash {
    size_t operator()(const BrickKey& key) const;
  };
  struct Shard {
    std::mutex mutex;
    std::unordered_map<BrickKey, std::shared_ptr<BrickEntry>, KeyHash> entries;
  };
  static constexpr int shardCount = 64;
  void evictIfNeeded();

  std::atomic<uint64_t> budget_;
  std::shared_ptr<std::atomic<int64_t>> bytes_;
  std::shared_ptr<BrickMemory> memory_ = std::make_shared<BrickMemory>();
  std::atomic<uint64_t> clock_{0};
  std::atomic<uint64_t> evictions_{0};
  std::mutex evictionMutex_;  // one evicting thread at a time; never taken on a cache hit
  std::vector<Shard> shards_;
};

}  // namespace fathom
