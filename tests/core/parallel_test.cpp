// parallelFor: every item once, and an exception in any worker (bad_alloc in a real render)
// reaches the caller after all workers stop, instead of terminating the process.
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <new>
#include <stdexcept>
#include <thread>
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
    // Each item takes a few microseconds (as a real one does), so that the thrower's unwinding
    // does not give the others time to finish every item first.
    EXPECT_THROW(glint::parallelFor(10000, threads,
                                    [&](int i, int) {
                                      ++ran;
                                      if (i == 17) throw std::bad_alloc();
                                      std::this_thread::sleep_for(std::chrono::microseconds(5));
                                    }),
                 std::bad_alloc);
    EXPECT_LT(ran.load(), 10000);  // the remaining items were not started
    EXPECT_THROW(glint::parallelFor(100, threads, [](int i, int) { if (i % 2) throw std::runtime_error("odd"); }),
                 std::runtime_error);
  }
}

// The pool's loops one after another with other thread counts, after a loop that threw: every
// item once, and thread ids within [0, threads).
TEST(ParallelFor, SuccessiveLoopsReuseThePool) {
  EXPECT_THROW(glint::parallelFor(100, 4, [](int i, int) { if (i == 3) throw std::runtime_error("x"); }), std::runtime_error);
  for (int round = 0; round < 200; ++round) {
    const int threads = 1 + round % 5, n = 1 + (round * 37) % 300;
    std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
    std::atomic<bool> badThread{false};
    glint::parallelFor(n, threads, [&](int i, int t) {
      hits[std::size_t(i)]++;
      if (t < 0 || t >= threads) badThread = true;
    });
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << "round " << round;
    EXPECT_FALSE(badThread.load());
  }
}

// A loop inside a loop (the pool is busy) and loops from two threads at once still run every
// item once.
TEST(ParallelFor, NestedAndConcurrentLoops) {
  std::vector<std::atomic<int>> hits(64 * 50);
  glint::parallelFor(64, 3, [&](int i, int) {
    glint::parallelFor(50, 2, [&](int j, int) { hits[std::size_t(i * 50 + j)]++; });
  });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  std::vector<std::atomic<int>> a(5000), b(5000);
  std::thread other([&] {
    for (int k = 0; k < 20; ++k) glint::parallelFor(250, 3, [&](int i, int) { a[std::size_t(k * 250 + i)]++; });
  });
  for (int k = 0; k < 20; ++k) glint::parallelFor(250, 3, [&](int i, int) { b[std::size_t(k * 250 + i)]++; });
  other.join();
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].load(), 1);
    EXPECT_EQ(b[i].load(), 1);
  }
}

}  // namespace
