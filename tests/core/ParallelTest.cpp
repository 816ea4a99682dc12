// The tasking layer: reductions, isolation from a cancelled caller, the serial switch.
#include <gtest/gtest.h>

#include <tbb/task_group.h>  // only to cancel a caller's task group, as a throwing task would

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

#include "fathom/core/Parallel.h"

namespace fathom {
namespace {

TEST(Parallel, ReduceSumsKnownValues) {
  const int64_t count = 1'000'003;  // not a multiple of the grain: a partial last range
  const int64_t sum = parallelReduce(
      int64_t(0), count, 1000, int64_t(0),
      [](int64_t begin, int64_t end, int64_t partial) {
        for (int64_t i = begin; i < end; ++i) partial += i;
        return partial;
      },
      [](int64_t a, int64_t b) { return a + b; });
  EXPECT_EQ(sum, count * (count - 1) / 2);
}

TEST(Parallel, ReduceOfAnEmptyRangeIsTheIdentity) {
  auto never = [](int64_t, int64_t, double) -> double { throw std::logic_error("called on an empty range"); };
  auto add = [](double a, double b) { return a + b; };
  EXPECT_EQ(parallelReduce(int64_t(5), int64_t(5), 1, 7.5, never, add), 7.5);
  EXPECT_EQ(parallelReduce(int64_t(5), int64_t(2), 1, 7.5, never, add), 7.5);
}

TEST(Parallel, ReduceKeepsTheOrderOfItsPartials) {
  // Partials of a non-commutative fold (concatenation) join lower indices first.
  const std::string joined = parallelReduce(
      int64_t(0), int64_t(2000), 7, std::string(),
      [](int64_t begin, int64_t end, std::string partial) {
        for (int64_t i = begin; i < end; ++i) partial += char('a' + i % 26);
        return partial;
      },
      [](std::string a, const std::string& b) { return a + b; });
  ASSERT_EQ(joined.size(), 2000u);
  for (size_t i = 0; i < joined.size(); ++i) ASSERT_EQ(joined[i], char('a' + i % 26)) << i;
}

TEST(Parallel, IsolatedWorkFinishesWhenTheCallersGroupIsCancelled) {
  std::atomic<int64_t> isolated{0}, plain{0};
  tbb::task_group_context caller;
  tbb::parallel_for(
      tbb::blocked_range<int>(0, 1),
      [&](const tbb::blocked_range<int>&) {
        caller.cancel_group_execution();  // what a sibling task's exception does
        auto count = [](std::atomic<int64_t>& counter) {
          return [&counter](int64_t begin, int64_t end) { counter += end - begin; };
        };
        runIsolated([&] { parallelFor(0, 1000, 1, count(isolated)); });
        parallelFor(0, 1000, 1, count(plain));
      },
      caller);
  EXPECT_EQ(isolated.load(), 1000);
  EXPECT_LT(plain.load(), 1000) << "a loop in a cancelled group ran whole: the test shows nothing";
}

TEST(Parallel, IsolatedWorkRunsOnTheCallingThreadAndPassesExceptionsOn) {
  const std::thread::id caller = std::this_thread::get_id();
  std::thread::id ran;
  runIsolated([&] { ran = std::this_thread::get_id(); });
  EXPECT_EQ(ran, caller);
  EXPECT_THROW(runIsolated([] { throw std::runtime_error("inside"); }), std::runtime_error);
}

TEST(Parallel, SerialScopeRunsEveryLoopOnTheCallingThread) {
  std::set<std::thread::id> threads;
  std::mutex mutex;
  auto record = [&](int64_t, int64_t) {
    std::lock_guard lock(mutex);
    threads.insert(std::this_thread::get_id());
  };
  {
    SerialScope serial;
    EXPECT_EQ(threadCount(), 1);
    parallelFor(0, 10000, 1, record);
  }
  EXPECT_EQ(threads, std::set<std::thread::id>{std::this_thread::get_id()});
}

}  // namespace
}  // namespace fathom
