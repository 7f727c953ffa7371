#include "daemon/common/seqlock.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace pointing {
namespace {

struct Snapshot {
  std::uint64_t a = 0;
  double b = 0;
  char pad[40] = {};
  std::uint64_t c = 0;  // always equals a: a torn read would show a != c
};

TEST(Seqlock, ReaderNeverSeesATornSnapshot) {
  Seqlock<Snapshot> lock;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    Snapshot s;
    for (std::uint64_t i = 1; !stop.load(); ++i) {
      s.a = i;
      s.b = static_cast<double>(i);
      s.c = i;
      lock.store(s);
    }
  });
  std::uint64_t reads = 0, torn = 0;
  for (int i = 0; i < 200000; ++i) {
    Snapshot out;
    if (lock.load(out)) {
      ++reads;
      if (out.a != out.c || out.b != static_cast<double>(out.a)) ++torn;
    }
  }
  stop = true;
  writer.join();
  EXPECT_GT(reads, 0U);
  EXPECT_EQ(torn, 0U);
}

TEST(Seqlock, VersionCountsStores) {
  Seqlock<Snapshot> lock;
  EXPECT_EQ(lock.version(), 0U);
  lock.store(Snapshot{});
  lock.store(Snapshot{});
  EXPECT_EQ(lock.version(), 2U);
}

}  // namespace
}  // namespace pointing
