#pragma once
// Runs work as the root of its own task tree, for two reasons the tasking layer's parallelFor does
// not cover:
// - cancellation: when a task throws (CancelledError for a superseded request), oneTBB cancels
//   the whole task group, including loops nested inside other tasks; those loops then return
//   early *without* an exception, so an operation's compute() would come back with half its
//   output written. Work run here cannot be cancelled from outside: it finishes, or it throws.
// - work isolation: a thread waiting inside this work (for its parallel loops) only picks up tasks
//   of this work, never an unrelated task that might wait for a lock this thread holds.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace fathom::detail {

template <class Work>
void runIsolated(Work&& work) {
  tbb::this_task_arena::isolate([&] {
    tbb::task_group_context context(tbb::task_group_context::isolated);
    tbb::parallel_for(tbb::blocked_range<int>(0, 1), [&](const tbb::blocked_range<int>&) { work(); }, context);
  });
}

}  // namespace fathom::detail
