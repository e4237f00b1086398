#include "sonarvision/core/time.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace sv {
namespace {

TEST(Time, SimulatedClockAdvancesOnlyWhenTold) {
  SimulatedClock c;
  EXPECT_EQ(ToSeconds(c.Now()), 0.0);
  c.Advance(std::chrono::milliseconds(250));
  EXPECT_DOUBLE_EQ(ToSeconds(c.Now()), 0.25);
  c.Set(TimePoint(std::chrono::seconds(3)));
  EXPECT_DOUBLE_EQ(ToSeconds(c.Now()), 3.0);
}

TEST(Time, SecondsRoundTrip) {
  EXPECT_EQ(FromSeconds(0.04), std::chrono::milliseconds(40));
  EXPECT_DOUBLE_EQ(ToSeconds(std::chrono::microseconds(1500)), 0.0015);
}

// Readings from several threads, between sleeps: each thread's readings never go back, each one
// lies within the steady_clock readings taken around it (measured from the clock's
// construction), a reading handed to another thread is never later than that thread's next one,
// and a sleep shows up in full.
TEST(Time, WallClockIsMonotonic) {
  using Steady = std::chrono::steady_clock;
  const Steady::time_point before_start = Steady::now();
  const WallClock w;
  const Steady::time_point after_start = Steady::now();
  constexpr int kThreads = 4, kReadings = 3000;
  std::atomic<std::int64_t> last_handed_ns{0};
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      TimePoint prev = w.Now();
      for (int i = 0; i < kReadings; ++i) {
        const std::int64_t handed = last_handed_ns.load();
        const Steady::time_point lo = Steady::now();
        const TimePoint now = w.Now();
        const Steady::time_point hi = Steady::now();
        const bool in_bounds = now.time_since_epoch() >= lo - after_start &&
                               now.time_since_epoch() <= hi - before_start;
        if (now < prev || !in_bounds || now.time_since_epoch().count() < handed) ++failures;
        last_handed_ns.store(std::max(handed, now.time_since_epoch().count()));
        prev = now;
        if (i % 500 == t) std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(failures.load(), 0);
  const TimePoint a = w.Now();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GE(w.Now() - a, std::chrono::milliseconds(20));
}

}  // namespace
}  // namespace sv
