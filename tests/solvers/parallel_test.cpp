// forEachIndex: every index once, whatever the number of threads; the first failure is
// rethrown after all threads have stopped.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

#include "solvers/parallel.hpp"

namespace cfplan::solvers {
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

}  // namespace
}  // namespace cfplan::solvers
