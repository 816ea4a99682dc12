#include "fathom/core/Parallel.h"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

namespace fathom {

int threadCount() {
  auto allowed = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
  int arena = tbb::this_task_arena::max_concurrency();
  return allowed > 0 && allowed < arena ? allowed : arena;
}

ThreadLimit::ThreadLimit(int threads)
    : control_(threads > 0 ? new tbb::global_control(tbb::global_control::max_allowed_parallelism,
                                                     size_t(threads))
                           : nullptr) {}

ThreadLimit::~ThreadLimit() { delete static_cast<tbb::global_control*>(control_); }

Pieces::Pieces(int64_t count, int64_t shortest)
    : total_(std::max<int64_t>(0, count)),
      pieces_(std::clamp<int64_t>(total_ / std::max<int64_t>(1, shortest), 1, 2 * int64_t(threadCount()))),
      size_((total_ + pieces_ - 1) / pieces_) {}

}  // namespace fathom
