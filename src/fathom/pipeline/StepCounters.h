#pragma once
// What the engine did for one step of a chain, counted while it works (relaxed atomics: they are
// statistics, not synchronization). One StepCounters exists per cache key, so the counters of an
// unchanged upstream step keep accumulating across edits of later steps.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace fathom {

struct StepCounters {
  std::atomic<uint64_t> bricksComputed{0};  // compute() calls (a brick, part of one, or a whole volume)
  std::atomic<uint64_t> voxelsComputed{0};  // output voxels those calls wrote (pointwise: voxels mapped)
  std::atomic<uint64_t> cacheHits{0};       // brick requests answered from the cache
  std::atomic<uint64_t> cacheMisses{0};     // brick requests that had to compute
  std::atomic<int64_t> bytesHeld{0};        // cached bricks and materialized volumes of this step
  std::atomic<uint64_t> nanoseconds{0};     // time in this step's compute (not its inputs)

  void addTime(uint64_t ns) { nanoseconds.fetch_add(ns, std::memory_order_relaxed); }
};

// A JSON-able snapshot of one step's counters (Session::stats).
struct StepStats {
  int step = 0;              // index in the document's step list
  std::string op;
  bool enabled = true;
  std::string evaluation;    // "cached" (neighborhood, brick cache), "folded" (pointwise, applied on the fly),
                             // "materialized" (reconstructed whole), "disabled"
  uint64_t bricksComputed = 0, voxelsComputed = 0, cacheHits = 0, cacheMisses = 0;
  int64_t bytesHeld = 0;
  double seconds = 0;
};

struct SessionStats {
  std::string mode;
  int channel = 0;
  uint64_t memoryBudget = 0;
  uint64_t bytesHeld = 0;   // all caches of the session together
  uint64_t cachedBricks = 0;
  uint64_t evictions = 0;
  std::vector<StepStats> steps;
};

}  // namespace fathom
