// A minimal fork-join helper: runs fn(i) for i in [0, n) on up to `threads` threads (the caller's
// and workers kept asleep between loops: one pool for the process, started when first needed; a
// loop that finds it busy, nested or from another thread, starts threads of its own).
// Work items are claimed dynamically; callers make each item's result independent of which
// thread runs it, so the output never depends on the thread count. `thread` is in [0, threads).
// The first exception a work item throws stops the remaining items and is rethrown to the caller.
#pragma once
#include <functional>

namespace glint {

int resolveThreadCount(int requested);  // 0 means hardware concurrency
void parallelFor(int n, int threads, const std::function<void(int item, int thread)>& fn);

}  // namespace glint
