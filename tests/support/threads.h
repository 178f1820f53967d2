#pragma once
// Running code on an exact number of threads, whatever the machine has: a determinism
// test on a 1-core runner must still run 2, 3 and 8 threads, not one thread several times.

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <utility>

namespace penumbra::test {

// The thread counts of the determinism tests: 1, a pair, an odd count, and more than most
// runners have cores.
inline constexpr int kThreadCounts[] = {1, 2, 3, 8};

// Runs f() in a TBB arena of exactly 'threads' threads (the global limit raised to allow
// it: TBB's default is the core count) and returns what it returns.
template <typename F>
auto RunOnThreads(int threads, F&& f) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
  tbb::task_arena arena(threads);
  return arena.execute([&] {
    EXPECT_EQ(tbb::this_task_arena::max_concurrency(), threads);
    return f();
  });
}

}  // namespace penumbra::test
