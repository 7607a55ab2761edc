// parallelFor: every item once, and an exception in any worker (bad_alloc in a real render)
// reaches the caller after all workers stop, instead of terminating the process.
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <new>
#include <stdexcept>
#include <vector>

namespace {

TEST(ParallelFor, RunsEveryItemOnce) {
  for (int threads : {1, 2, 7}) {
    std::vector<std::atomic<int>> hits(1000);
    glint::parallelFor(1000, threads, [&](int i, int) { hits[std::size_t(i)]++; });
    for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  }
}

TEST(ParallelFor, AWorkersExceptionReachesTheCaller) {
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE(threads);
    std::atomic<int> ran{0};
    EXPECT_THROW(glint::parallelFor(10000, threads,
                                    [&](int i, int) {
                                      ++ran;
                                      if (i == 17) throw std::bad_alloc();
                                    }),
                 std::bad_alloc);
    EXPECT_LT(ran.load(), 10000);  // the remaining items were not started
    EXPECT_THROW(glint::parallelFor(100, threads, [](int i, int) { if (i % 2) throw std::runtime_error("odd"); }),
                 std::runtime_error);
  }
}

}  // namespace
