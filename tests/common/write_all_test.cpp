// write_all: a buffer larger than a pipe's capacity arrives whole through short writes; a bad
// descriptor and a closed reader are reported by their errno.
#include "daemon/common/write_all.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace pointing {
namespace {

TEST(WriteAll, ABufferLargerThanAPipeArrivesWhole) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const std::string sent(1 << 20, 'x');  // 16× a pipe's default 64 KiB: write(2) returns short
  std::string received;
  std::thread reader([&] {
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;)
      received.append(buf, static_cast<std::size_t>(n));
  });
  EXPECT_EQ(write_all(fds[1], sent.data(), sent.size()), 0);
  ::close(fds[1]);
  reader.join();
  ::close(fds[0]);
  EXPECT_EQ(received, sent);
}

TEST(WriteAll, ErrorsAreTheirErrno) {
  EXPECT_EQ(write_all(-1, "a", 1), EBADF);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old);
  EXPECT_EQ(write_all(fds[1], "a", 1), EPIPE);
  ::sigaction(SIGPIPE, &old, nullptr);
  ::close(fds[1]);
  EXPECT_EQ(write_all(-1, "", 0), 0);  // nothing to write is not an error
}

}  // namespace
}  // namespace pointing
