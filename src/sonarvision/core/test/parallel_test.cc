#include "sonarvision/core/parallel.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <thread>

namespace sv {
namespace {

TEST(ParallelFor, EveryIndexOnceWhateverTheThreadCount) {
  for (int jobs : {1, 2, 3, 8}) {
    std::vector<int> hits(100, 0);
    int calls = 0;
    ParallelFor(
        100, jobs, [&](int i) { ++hits[static_cast<std::size_t>(i)]; },
        [&](int done, int n) {
          ++calls;
          EXPECT_EQ(n, 100);
          EXPECT_LE(done, n);
        });
    EXPECT_EQ(hits, std::vector<int>(100, 1)) << jobs;
    EXPECT_EQ(calls, 100);
  }
  ParallelFor(0, 4, [](int) { FAIL(); });
}

TEST(ParallelFor, OneJobRunsOnTheCallersThreadInOrder) {
  const std::thread::id me = std::this_thread::get_id();
  std::vector<int> order;
  ParallelFor(5, 1, [&](int i) {
    EXPECT_EQ(std::this_thread::get_id(), me);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(ParallelFor, TheFirstErrorIsRethrownAfterTheThreadsStop) {
  for (int jobs : {1, 3}) {
    std::atomic<int> ran{0};
    EXPECT_THROW(ParallelFor(1000, jobs,
                             [&](int i) {
                               ++ran;
                               if (i == 10) throw std::runtime_error("ten");
                             }),
                 std::runtime_error);
    if (jobs == 1) {
      EXPECT_EQ(ran.load(), 11);  // the hand-out stopped at the error
    }
  }
}

}  // namespace
}  // namespace sv
