#include "sonarvision/fusion/mailbox.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace sv {
namespace {

TimePoint At(int ms) { return TimePoint(std::chrono::milliseconds(ms)); }

TEST(Mailbox, KeepsOnlyTheLatestValueWithItsStamp) {
  Mailbox<int> m;
  EXPECT_FALSE(m.Latest().has_value());
  m.Put(1, At(10));
  m.Put(2, At(20));
  const auto s = m.Latest();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->value, 2);
  EXPECT_EQ(s->stamp, At(20));
  EXPECT_EQ(s->sequence, 2u);
}

TEST(Mailbox, StaleValuesCountAsMissing) {
  Mailbox<int> m;
  m.Put(7, At(100));
  EXPECT_TRUE(m.Fresh(At(150), std::chrono::milliseconds(50)).has_value());
  EXPECT_FALSE(m.Fresh(At(151), std::chrono::milliseconds(50)).has_value());
}

TEST(Mailbox, StopWakesWaitersAndRefusesValues) {
  Mailbox<int> m;
  std::thread waiter([&] { EXPECT_FALSE(m.WaitNewer(0, std::chrono::seconds(10)).has_value()); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  m.Stop();
  waiter.join();
  m.Put(3, At(1));
  EXPECT_FALSE(m.Latest().has_value());
  EXPECT_TRUE(m.stopped());
}

TEST(Mailbox, ReadersSeeIncreasingSequencesWhileAWriterRaces) {
  Mailbox<std::vector<double>> m;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 1; i <= 20000; ++i) m.Put(std::vector<double>(8, double(i)), At(i));
    done = true;
  });
  std::uint64_t last = 0;
  int reads = 0;
  while (!done || reads == 0) {
    if (auto s = m.Latest()) {
      EXPECT_GE(s->sequence, last);
      // A value is never torn: all eight entries come from the same Put.
      for (double v : s->value) EXPECT_EQ(v, s->value[0]);
      EXPECT_EQ(s->stamp, At(static_cast<int>(s->value[0])));
      last = s->sequence;
      ++reads;
    }
  }
  writer.join();
  EXPECT_EQ(m.Latest()->sequence, 20000u);
  const auto w = m.WaitNewer(19999, std::chrono::milliseconds(1));
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->sequence, 20000u);
}

}  // namespace
}  // namespace sv
