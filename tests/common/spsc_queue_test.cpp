#include "daemon/common/spsc_queue.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace pointing {
namespace {

TEST(SpscQueue, DropsAndCountsWhenFull) {
  SpscQueue<int, 4> q;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(q.push(i));
  EXPECT_FALSE(q.push(99));
  EXPECT_FALSE(q.push(100));
  EXPECT_EQ(q.dropped(), 2U);
  EXPECT_EQ(q.pushed(), 4U);
  int v = -1;
  ASSERT_TRUE(q.pop(v));
  EXPECT_EQ(v, 0);  // oldest first; dropped items never displaced queued ones
  EXPECT_TRUE(q.push(5));
  int n = 0;
  q.consume_all([&](int) { ++n; });
  EXPECT_EQ(n, 4);
  EXPECT_FALSE(q.pop(v));
}

TEST(SpscQueue, TwoThreadsLoseNothingBelowCapacityAndCountTheRest) {
  SpscQueue<std::uint64_t, 1024> q;
  constexpr std::uint64_t kItems = 200000;
  std::uint64_t received = 0, last = 0;
  bool ordered = true;
  std::atomic<bool> done{false};
  std::thread consumer([&] {
    std::uint64_t v;
    while (!done.load() || q.read_available() > 0) {
      while (q.pop(v)) {
        if (received > 0 && v <= last) ordered = false;
        last = v;
        ++received;
      }
    }
  });
  for (std::uint64_t i = 1; i <= kItems; ++i) q.push(i);
  done = true;
  consumer.join();
  EXPECT_TRUE(ordered);
  EXPECT_EQ(received + q.dropped(), kItems);
}

}  // namespace
}  // namespace pointing
