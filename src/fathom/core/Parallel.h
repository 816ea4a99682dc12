#pragma once
// The one tasking layer: every parallel loop, reduction and isolated piece of work in fathom goes
// through here (oneTBB underneath), so thread count, serial debugging and isolation are decided in
// one place. Nothing outside core/Parallel.* names oneTBB.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cstdint>
#include <utility>

namespace fathom {

// Calls body(begin, end) on disjoint sub-ranges of [begin, end) in parallel; `grain` is the
// smallest range worth a task.
template <class Body>
void parallelFor(int64_t begin, int64_t end, int64_t grain, Body&& body) {
  if (end <= begin) return;
  tbb::parallel_for(tbb::blocked_range<int64_t>(begin, end, grain > 0 ? grain : 1),
                    [&](const tbb::blocked_range<int64_t>& range) { body(range.begin(), range.end()); });
}

// Folds [begin, end) in parallel: body(begin, end, partial) returns `partial` with the sub-range
// folded in, combine(a, b) joins two partials (a covers the lower indices). Each partial starts
// from `identity`. How the range is split, and so how floating-point sums round, depends on the
// scheduling: exact only for exact operations (min, max, integer sums).
template <class T, class Body, class Combine>
T parallelReduce(int64_t begin, int64_t end, int64_t grain, T identity, Body&& body, Combine&& combine) {
  if (end <= begin) return identity;
  return tbb::parallel_reduce(
      tbb::blocked_range<int64_t>(begin, end, grain > 0 ? grain : 1), identity,
      [&](const tbb::blocked_range<int64_t>& range, T partial) {
        return body(range.begin(), range.end(), std::move(partial));
      },
      [&](T a, T b) { return combine(std::move(a), std::move(b)); });
}

// A few contiguous pieces of [0, count), two per thread and none shorter than `shortest`, for
// work that keeps state per piece too large for a reduction's many partials (a histogram of
// 65536 counts): allocate `count()` of it, then run forEach(body(piece, begin, end)) in parallel.
class Pieces {
 public:
  Pieces(int64_t count, int64_t shortest);
  int64_t count() const { return pieces_; }
  template <class Body>
  void forEach(Body&& body) const {
    parallelFor(0, pieces_, 1, [&](int64_t first, int64_t last) {
      for (int64_t piece = first; piece < last; ++piece)
        body(piece, piece * size_, std::min(total_, (piece + 1) * size_));
    });
  }

 private:
  int64_t total_, pieces_, size_;
};

// Runs work() on this thread as the root of its own task tree, for two reasons:
// - cancellation: when a task throws (CancelledError for a superseded request), oneTBB cancels
//   its whole task group, including loops nested inside other tasks; those loops then return
//   early *without* an exception, so a computation would come back with half its output
//   written. Work run here cannot be cancelled from outside: it finishes, or it throws.
// - work isolation: a thread waiting inside this work (for its parallel loops) only picks up tasks
//   of this work, never an unrelated task that might wait for a lock this thread holds.
template <class Work>
void runIsolated(Work&& work) {
  tbb::this_task_arena::isolate([&] {
    tbb::task_group_context context(tbb::task_group_context::isolated);
    tbb::parallel_for(tbb::blocked_range<int>(0, 1), [&](const tbb::blocked_range<int>&) { work(); }, context);
  });
}

// Number of worker threads the current arena uses.
int threadCount();

// Limits the threads used while alive (the command's --threads). Limits nest: the smallest one
// alive applies.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  void* control_;
};

// While alive, every parallel loop runs on the thread that calls it: the serial switch for
// debugging a race or reading a stack trace (`fathom --threads 1` does the same for a command).
class SerialScope : public ThreadLimit {
 public:
  SerialScope() : ThreadLimit(1) {}
};

}  // namespace fathom
