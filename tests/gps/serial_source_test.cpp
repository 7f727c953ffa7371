// GPS-15, GPS-16: SerialGpsSource over a real pseudo-terminal with the fake receiver on the
// master side: fixes arrive, fix loss above 18 km is reported, and a receiver that vanishes and
// comes back (PTY hang-up, new PTY behind the same symlink) is reopened with back-off.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <functional>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "drivers/gps/serial_gps_source.hpp"
#include "tests/fakes/gps/fake_gps_pty.hpp"

namespace pointing::drivers::gps {
namespace {

using namespace std::chrono_literals;
using fakes::gps::FakeGpsPty;
using fakes::gps::FakeGpsPtyConfig;
using fakes::gps::FakeGpsState;

constexpr std::int64_t kUtc0_ns = 1782036000LL * 1'000'000'000LL;  // 2026-06-21T10:00:00Z

// Runs `io` until `done()` or the deadline; true if done.
bool run_until(boost::asio::io_context& io, const std::function<bool()>& done,
               std::chrono::milliseconds deadline = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + deadline;
  while (!done() && std::chrono::steady_clock::now() < end) {
    io.run_for(10ms);
    if (io.stopped()) io.restart();
  }
  return done();
}

FakeGpsPtyConfig pty_config(const std::string& symlink) {
  FakeGpsPtyConfig c;
  c.symlink_path = symlink;
  return c;
}

class SerialSource : public ::testing::Test {
 protected:
  SerialSource()
      : link_(std::string("/tmp/pointing_gps_test_") + std::to_string(::getpid())),
        fake_(pty_config(link_)),
        source_(io_,
                SerialGpsConfig{.device = link_,
                                .baud = 4800,
                                .parser = {},
                                .backoff = {.initial = 20ms, .max = 100ms},
                                .silence_timeout = 5000ms},
                [this](const GpsFix& f) { fixes_.push_back(f); }) {}

  FakeGpsState state(int second, double height_m = 1200.0) const {
    FakeGpsState s;
    s.utc_unix_ns = kUtc0_ns + second * 1'000'000'000LL;
    s.lat_deg = 67.8893;
    s.lon_deg = 21.1041;
    s.height_hae_m = height_m;
    s.geoid_sep_m = 24.1;
    return s;
  }

  // Emit one burst per 20 ms of wall time (simulated seconds) while running.
  void pump(int first_second, int count, double height_m = 1200.0) {
    for (int i = 0; i < count; ++i) {
      fake_.emit(state(first_second + i, height_m));
      io_.run_for(20ms);
      if (io_.stopped()) io_.restart();
    }
  }

  std::string link_;
  boost::asio::io_context io_;
  FakeGpsPty fake_;
  std::vector<GpsFix> fixes_;
  SerialGpsSource source_;
};

TEST_F(SerialSource, DeliversFixesFromTheReceiver) {
  source_.start();
  ASSERT_TRUE(run_until(io_, [&] { return source_.status().state == LinkState::connected; }));
  pump(0, 5);
  ASSERT_TRUE(run_until(io_, [&] { return fixes_.size() >= 10; }));
  const GpsFix& f = fixes_.back();
  EXPECT_EQ(f.source, GpsSourceKind::serial_nmea);
  EXPECT_EQ(f.mode, GpsFixMode::fix_3d);
  EXPECT_TRUE(f.utc_valid);
  EXPECT_EQ(f.utc_unix_ns, kUtc0_ns + 4'000'000'000LL);
  EXPECT_NEAR(f.lat_deg, 67.8893, 2e-6);
  EXPECT_NEAR(f.height_hae_m, 1200.0, 0.11);
  EXPECT_GT(f.t_mono_ns, 0);
  const auto st = source_.status();
  EXPECT_EQ(st.connects, 1u);
  EXPECT_EQ(st.framer.bad_checksum, 0u);
  EXPECT_EQ(st.nmea.bad_field, 0u);
  EXPECT_GE(st.fixes, 10u);
}

TEST_F(SerialSource, ReportsFixLossAbove18km) {
  source_.start();
  ASSERT_TRUE(run_until(io_, [&] { return source_.status().state == LinkState::connected; }));
  pump(0, 3, 17'500.0);
  pump(3, 3, 18'500.0);
  ASSERT_TRUE(run_until(io_, [&] { return fixes_.size() >= 12; }));
  const GpsFix& f = fixes_.back();
  EXPECT_EQ(f.mode, GpsFixMode::no_fix);
  EXPECT_FALSE(f.position_valid);
  EXPECT_LT(f.last_fix_mono_ns, f.t_mono_ns);
  EXPECT_NEAR(f.height_hae_m, 17'500.0, 0.11) << "flies on its last fix";
}

TEST_F(SerialSource, ReopensWithBackoffWhenTheDeviceVanishes) {
  source_.start();
  ASSERT_TRUE(run_until(io_, [&] { return source_.status().state == LinkState::connected; }));
  pump(0, 2);
  ASSERT_TRUE(run_until(io_, [&] { return fixes_.size() >= 4; }));

  fake_.hang_up();  // the slave now returns EIO, then the node disappears
  ASSERT_TRUE(run_until(io_, [&] { return source_.status().disconnects >= 1; }));
  ASSERT_TRUE(run_until(io_, [&] { return source_.status().open_failures >= 2; }))
      << "retries while the device is missing";
  EXPECT_EQ(source_.status().state, LinkState::backing_off);

  fake_.reopen();  // a new PTY behind the same symlink
  ASSERT_TRUE(run_until(io_, [&] { return source_.status().connects == 2; }));
  const std::size_t before = fixes_.size();
  pump(10, 3);
  ASSERT_TRUE(run_until(io_, [&] { return fixes_.size() >= before + 4; }));
  EXPECT_EQ(fixes_.back().utc_unix_ns, kUtc0_ns + 12'000'000'000LL);
  source_.stop();
  EXPECT_EQ(source_.status().state, LinkState::stopped);
}

TEST(SerialSourceSilent, SilentPortIsReopened) {
  // A receiver that stops talking while its port stays open (a wedged USB adapter).
  FakeGpsPty fake;
  boost::asio::io_context io;
  SerialGpsSource src(io,
                      SerialGpsConfig{.device = fake.slave_path(),
                                      .baud = 4800,
                                      .parser = {},
                                      .backoff = {.initial = 10ms, .max = 40ms},
                                      .silence_timeout = 100ms},
                      nullptr);
  src.start();
  ASSERT_TRUE(run_until(io, [&] { return src.status().silence_timeouts >= 2; }));
  EXPECT_GE(src.status().connects, 2u) << "reopened after each silence";
  EXPECT_EQ(src.status().disconnects, 0u);
}

TEST(SerialSourceMissing, MissingDeviceIsRetriedNotFatal) {
  boost::asio::io_context io;
  SerialGpsSource src(io,
                      SerialGpsConfig{.device = "/nonexistent/gps0",
                                      .baud = 4800,
                                      .parser = {},
                                      .backoff = {.initial = 10ms, .max = 40ms},
                                      .silence_timeout = 5000ms},
                      nullptr);
  src.start();
  ASSERT_TRUE(run_until(io, [&] { return src.status().open_failures >= 3; }));
  EXPECT_EQ(src.status().connects, 0u);
  EXPECT_NE(src.status().last_error, 0);
}

}  // namespace
}  // namespace pointing::drivers::gps
