// STAR-6, STAR-7: the star camera's link over a real pseudo-terminal and over a Unix stream socket:
// reports arrive stamped on arrival, and a link that is missing at start is retried with back-off.
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/write.hpp>

#include "daemon/common/mono_clock.hpp"
#include "drivers/starcam/starcam_source.hpp"
#include "tests/fakes/starcam/fake_starcam_pty.hpp"
#include "tests/fakes/starcam/starcam_lines.hpp"

namespace pointing::drivers::starcam {
namespace {

using namespace std::chrono_literals;
namespace fake = fakes::starcam;

bool run_until(boost::asio::io_context& io, const std::function<bool()>& done,
               std::chrono::milliseconds deadline = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (!done() && std::chrono::steady_clock::now() < end) {
    io.run_for(10ms);
    if (io.stopped()) io.restart();
  }
  return done();
}

StarcamLinkConfig link_config(StarcamTransport transport, const std::string& device) {
  StarcamLinkConfig c;
  c.transport = transport;
  c.device = device;
  c.retry_first_s = 0.02;
  c.retry_max_s = 0.1;
  return c;
}

// STAR-6: solutions over a PTY at the camera's 115200 8N1, stamped when they arrive.
TEST(StarcamSource, DeliversReportsOverAPty) {
  fake::FakeStarcamPty pty(std::string("/tmp/pointing_starcam_test_") + std::to_string(::getpid()));
  boost::asio::io_context io;
  std::vector<StarcamReport> reports;
  StarcamSource source(io, link_config(StarcamTransport::serial, pty.device_path()),
                       [&](const StarcamReport& r) { reports.push_back(r); });
  source.start();
  ASSERT_TRUE(run_until(io, [&] { return source.status().state == StarcamLinkState::connected; }));
  const std::int64_t before_ns = mono_now_ns();
  pty.write(fake::solution_line(1798012800.25, 45.0, 30.0, 5.0, 30.0, 180.0));
  pty.write(fake::no_solution_line(1798012801.25, "smear"));
  ASSERT_TRUE(run_until(io, [&] { return reports.size() == 2; }));
  EXPECT_TRUE(reports[0].solved);
  EXPECT_GE(reports[0].t_arrival_mono_ns, before_ns);
  EXPECT_EQ(reports[1].reason, NoSolutionReason::smear);
  EXPECT_EQ(source.status().parser.solutions, 1u);
  source.stop();
}

// STAR-7: the solver's Unix socket, absent at start: retried until it appears.
TEST(StarcamSource, RetriesAMissingSocketThenReads) {
  const std::string path = std::string("/tmp/pointing_starcam_sock_") + std::to_string(::getpid());
  ::unlink(path.c_str());
  boost::asio::io_context io;
  std::vector<StarcamReport> reports;
  StarcamSource source(io, link_config(StarcamTransport::unix_socket, path),
                       [&](const StarcamReport& r) { reports.push_back(r); });
  source.start();
  ASSERT_TRUE(run_until(io, [&] { return source.status().open_failures >= 2; }));
  boost::asio::local::stream_protocol::acceptor acceptor(io,
                                                         boost::asio::local::stream_protocol::endpoint(path));
  boost::asio::local::stream_protocol::socket peer(io);
  bool accepted = false;
  acceptor.async_accept(peer, [&](const boost::system::error_code& ec) { accepted = !ec; });
  ASSERT_TRUE(run_until(io, [&] { return accepted; }));
  boost::asio::write(peer,
                     boost::asio::buffer(fake::solution_line(1798012800.0, 1.0, 2.0, 3.0, 30.0, 180.0)));
  ASSERT_TRUE(run_until(io, [&] { return reports.size() == 1; }));
  EXPECT_EQ(source.status().state, StarcamLinkState::connected);
  source.stop();
  ::unlink(path.c_str());
}

// The fake's far end (tests/fakes/common) never blocks its owner, a bench thread that
// runs the world: with nobody reading, what the PTY cannot hold is counted as dropped.
TEST(FakeSerialPty, AWriteNobodyReadsNeverBlocksAndCountsWhatIsDropped) {
  fake::FakeStarcamPty pty;
  const std::string megabyte(1 << 20, 'x');
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(pty.write(megabyte));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  EXPECT_GT(pty.dropped_bytes(), 0u);
  EXPECT_EQ(pty.written_bytes() + pty.dropped_bytes(), megabyte.size());
  pty.hang_up();
  EXPECT_FALSE(pty.write("after the hang-up"));
}

}  // namespace
}  // namespace pointing::drivers::starcam
