#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace glint {

int resolveThreadCount(int requested) {
  if (requested > 0) return requested;
  unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : int(hw);
}

namespace {

// One loop's items, claimed dynamically by whichever threads run it. An exception in a work item
// (bad_alloc, a glint::Error) stops the loop and is kept for the caller: never std::terminate.
struct Loop {
  const std::function<void(int, int)>* fn = nullptr;
  int n = 0;
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex errorMutex;

  void work(int thread) {
    try {
      for (int i = next.fetch_add(1, std::memory_order_relaxed); i < n; i = next.fetch_add(1, std::memory_order_relaxed))
        (*fn)(i, thread);
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!error) error = std::current_exception();
      next.store(n, std::memory_order_relaxed);
    }
  }
};

// Threads of its own for one loop (the pool is busy: a nested loop, or one from another thread).
void runOnNewThreads(Loop& loop, int threads) {
  std::vector<std::thread> pool;
  pool.reserve(std::size_t(threads - 1));
  try {
    for (int t = 1; t < threads; ++t) pool.emplace_back([&loop, t] { loop.work(t); });
  } catch (const std::system_error&) {
    // A thread could not be started: those that did, and this one, do the work.
  }
  loop.work(0);
  for (auto& th : pool) th.join();
}

// The worker threads, started when first needed and kept for the process, so that a frame's
// stages (each a parallelFor) wake sleeping threads instead of starting new ones (issue 14:
// thread start-up per stage stalls when a core is taken). One loop at a time; the caller's thread
// is thread 0 and works too, workers 0 .. helpers - 1 are threads 1 .. helpers.
class Pool {
public:
  static Pool& instance() {
    static Pool pool;
    return pool;
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : threads_) t.join();
  }

  // Runs `loop` on `threads` threads (this one included); false, doing nothing, while busy.
  bool tryRun(Loop& loop, int threads) {
    bool idle = false;
    if (!busy_.compare_exchange_strong(idle, true, std::memory_order_acquire)) return false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const int helpers = threads - 1;
      while (int(threads_.size()) < helpers) {
        try {
          // The worker starts having seen this generation, so it takes part in the one below.
          threads_.emplace_back([this, index = int(threads_.size()), seen = generation_] { workerLoop(index, seen); });
        } catch (...) {
          break;  // those that started, and this thread, do the work
        }
      }
      loop_ = &loop;
      helpers_ = std::min(helpers, int(threads_.size()));
      active_ = 0;
      ++generation_;
    }
    wake_.notify_all();
    loop.work(0);
    {
      // Every item is claimed now: wait for the workers still running theirs, not for those that
      // have not woken yet (under a competing load a worker may wait a whole time slice for a
      // core); those find the loop closed and go back to sleep.
      std::unique_lock<std::mutex> lock(mutex_);
      loop_ = nullptr;
      finished_.wait(lock, [this] { return active_ == 0; });
    }
    busy_.store(false, std::memory_order_release);
    return true;
  }

private:
  Pool() = default;

  void workerLoop(int index, std::uint64_t seen) {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= helpers_ || !loop_) continue;  // not needed, or woken after the loop closed
      Loop* loop = loop_;
      ++active_;
      lock.unlock();
      loop->work(index + 1);
      lock.lock();
      if (--active_ == 0) finished_.notify_one();
    }
  }
  std::atomic<bool> busy_{false};
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::vector<std::thread> threads_;
  Loop* loop_ = nullptr;
  int helpers_ = 0, active_ = 0;  // active_: workers inside the open loop
  std::uint64_t generation_ = 0;
  bool stop_ = false;
};

}  // namespace

void parallelFor(int n, int threads, const std::function<void(int, int)>& fn) {
  if (n <= 0) return;
  threads = std::max(1, std::min(threads, n));
  if (threads == 1) {
    for (int i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  Loop loop;
  loop.fn = &fn;
  loop.n = n;
  if (!Pool::instance().tryRun(loop, threads)) runOnNewThreads(loop, threads);
  if (loop.error) std::rethrow_exception(loop.error);
}

}  // namespace glint
