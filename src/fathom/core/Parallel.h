#pragma once
// The one tasking layer: every parallel loop in fathom goes through here (oneTBB underneath), so
// thread count, serial debugging and later cancellation are decided in one place.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdint>

namespace fathom {

// Calls body(begin, end) on disjoint sub-ranges of [begin, end) in parallel; `grain` is the
// smallest range worth a task.
template <class Body>
void parallelFor(int64_t begin, int64_t end, int64_t grain, Body&& body) {
  if (end <= begin) return;
  tbb::parallel_for(tbb::blocked_range<int64_t>(begin, end, grain > 0 ? grain : 1),
                    [&](const tbb::blocked_range<int64_t>& range) { body(range.begin(), range.end()); });
}

// Number of worker threads the current arena uses.
int threadCount();

// Limits the threads used while alive (the command's --threads); one per process front end.
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  void* control_;
};

}  // namespace fathom
