// forEachIndex: every index once, whatever the number of threads; the first failure is
// rethrown after all threads have stopped; with workers, each worker makes one call at a
// time (per-worker state needs no lock).
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "core/parallel.hpp"

#ifdef __linux__
#include <sched.h>
#endif

namespace cfplan {
namespace {

TEST(ForEachIndex, CallsEveryIndexOnceOnAnyNumberOfThreads) {
  for (unsigned threads : {0u, 1u, 2u, 7u}) {
    std::vector<std::atomic<int>> calls(101);
    forEachIndex(calls.size(), threads, [&](std::size_t i) { ++calls[i]; });
    for (std::size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i].load(), 1) << "index " << i << ", " << threads << " threads";
  }
  forEachIndex(0, 4, [](std::size_t) { FAIL() << "no index to call"; });
}

TEST(ForEachIndex, RethrowsTheFailureAfterEveryThreadHasStopped) {
  std::atomic<int> running{0}, finished{0};
  auto work = [&](std::size_t i) {
    ++running;
    if (i == 3) {
      --running;
      throw std::runtime_error("index 3");
    }
    ++finished;
    --running;
  };
  EXPECT_THROW(forEachIndex(50, 3, work), std::runtime_error);
  EXPECT_EQ(running.load(), 0);  // nothing still at work when it returned
  // On one thread, in order: 0, 1 and 2 ran, nothing after the failure.
  finished = 0;
  EXPECT_THROW(forEachIndex(50, 1, work), std::runtime_error);
  EXPECT_EQ(finished.load(), 3);
}

TEST(ForEachIndex, EachWorkerMakesOneCallAtATime) {
  EXPECT_EQ(workerCount(0, 4), 1u);
  EXPECT_EQ(workerCount(3, 8), 3u);
  EXPECT_EQ(workerCount(100, 2), 2u);
  EXPECT_GE(workerCount(100, 0), 1u);
  for (unsigned threads : {1u, 2u, 5u}) {
    const unsigned workers = workerCount(200, threads);
    std::vector<std::atomic<int>> busy(workers), calls(200);
    std::atomic<bool> overlapped{false}, out_of_range{false};
    forEachIndexOnWorkers(200, threads, [&](std::size_t i, unsigned worker) {
      if (worker >= workers) {
        out_of_range = true;
        return;
      }
      if (busy[worker]++ != 0) overlapped = true;
      ++calls[i];
      --busy[worker];
    });
    EXPECT_FALSE(out_of_range) << threads << " threads";
    EXPECT_FALSE(overlapped) << threads << " threads";
    for (std::size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i].load(), 1) << "index " << i;
  }
}

#ifdef __linux__
// Held to one core (as `taskset -c` does), the default is one worker.
TEST(ForEachIndex, OneWorkerPerCoreTheProcessMayUse) {
  cpu_set_t before;
  CPU_ZERO(&before);
  ASSERT_EQ(sched_getaffinity(0, sizeof before, &before), 0);
  EXPECT_EQ(availableCores(), static_cast<unsigned>(CPU_COUNT(&before)));
  int first = 0;
  while (!CPU_ISSET(first, &before)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
  const unsigned cores = availableCores(), workers = workerCount(100, 0);
  ASSERT_EQ(sched_setaffinity(0, sizeof before, &before), 0);
  EXPECT_EQ(cores, 1u);
  EXPECT_EQ(workers, 1u);
}
#endif

}  // namespace
}  // namespace cfplan
