// Requirements I2C-3, I2C-4 (drivers/i2c/README.md): the socket transport end to end — drivers
// in the test thread, fake chips behind I2cSocketServer in its own thread, real clock.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "daemon/common/mono_clock.hpp"
#include "drivers/i2c/hmc5883l/hmc5883l.hpp"
#include "drivers/i2c/mpu9150/mpu9150.hpp"
#include "drivers/i2c/socket_i2c.hpp"
#include "tests/fakes/i2c/fake_hmc5883l.hpp"
#include "tests/fakes/i2c/fake_i2c_bus.hpp"
#include "tests/fakes/i2c/fake_mpu9150.hpp"
#include "tests/fakes/i2c/i2c_socket_server.hpp"

namespace pointing::drivers::i2c {
namespace {

using fakes::i2c::FakeHmc5883l;
using fakes::i2c::FakeI2cBus;
using fakes::i2c::FakeMpu9150;
using fakes::i2c::I2cSocketServer;

std::string socket_path(const char* tag) {
  return "/tmp/pointing-i2c-test-" + std::to_string(::getpid()) + "-" + tag + ".sock";
}

struct Bench {
  FakeI2cBus bus{"fake"};
  FakeMpu9150 mpu{mono_now_ns};
  FakeHmc5883l hmc{mono_now_ns};
  I2cSocketServer server;
  explicit Bench(const char* tag) : server(socket_path(tag), bus) {
    bus.attach(mpu);
    bus.attach(hmc);
    server.start();
  }
};

// Functional tests allow for a loaded CI host; the deadline itself is tested separately.
SocketI2cOptions relaxed() {
  SocketI2cOptions o;
  o.timeout_ns = 1'000'000'000;
  return o;
}

int raw_connect(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::memcpy(sa.sun_path, path.c_str(), path.size() + 1);
  EXPECT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof(sa)), 0);
  return fd;
}

TEST(SocketI2c, ConnectFailureNamesThePath) {  // I2C-3, I2C-16
  const auto r = SocketI2c::connect("/tmp/pointing-no-such-server.sock");
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().error, I2cError::disconnected);
  EXPECT_NE(r.error().message.find("/tmp/pointing-no-such-server.sock"), std::string::npos);
}

TEST(SocketI2c, RegisterTransactionsAndNackCrossTheSocket) {  // I2C-3
  Bench b("tx");
  auto bus = SocketI2c::connect(b.server.path(), relaxed());
  ASSERT_TRUE(bus.has_value()) << bus.error().message;
  std::uint8_t who = 0;
  ASSERT_TRUE(read_regs(**bus, 0x68, 0x75, {&who, 1}).has_value());
  EXPECT_EQ(who, 0x68);
  ASSERT_TRUE(write_reg(**bus, 0x68, 0x19, 9).has_value());
  EXPECT_EQ(b.mpu.peek(0x19), 9);
  const auto st = read_regs(**bus, 0x50, 0x00, {&who, 1});  // nobody at 0x50
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().error, I2cError::nack);
  EXPECT_EQ(st.error().sys_errno, EREMOTEIO);
  EXPECT_EQ((*bus)->name(), "socket:" + b.server.path());
}

TEST(SocketI2c, DriversRunEndToEndThroughTheServer) {  // I2C-4
  Bench b("e2e");
  b.mpu.set_specific_force_mps2({0.0, 3.0, -9.0});
  b.mpu.set_rate_rps({0.05, 0.0, -0.05});
  b.hmc.set_field_ut({18.0, -4.0, 35.0});
  auto bus = SocketI2c::connect(b.server.path(), relaxed());
  ASSERT_TRUE(bus.has_value());
  Mpu9150 imu(**bus, Mpu9150Config{});
  Hmc5883lConfig hcfg;
  hcfg.run_self_test = false;
  Hmc5883l mag(**bus, hcfg);
  ASSERT_TRUE(imu.start().has_value());
  ASSERT_TRUE(mag.start().has_value());
  std::vector<ImuSample> imu_samples;
  std::vector<MagSample> mag_samples;
  const std::int64_t end = mono_now_ns() + 600'000'000;
  while (mono_now_ns() < end) {
    if (auto s = imu.poll()) imu_samples.push_back(*s);
    if (auto m = mag.poll()) mag_samples.push_back(*m);
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ASSERT_GE(imu_samples.size(), 40u);  // ≥ 0.45 s at 200 Hz, allowing for a loaded CI machine
  ASSERT_FALSE(mag_samples.empty());
  EXPECT_NEAR(imu_samples.back().accel_mps2[1], 3.0, 0.002);
  EXPECT_NEAR(imu_samples.back().accel_mps2[2], -9.0, 0.002);
  EXPECT_NEAR(imu_samples.back().gyro_rps[2], -0.05, 0.0003);
  EXPECT_NEAR(mag_samples.back().field_ut[2], 35.0, 0.1);
  EXPECT_GT(imu_samples.back().t_mono_ns, imu_samples.front().t_mono_ns);
}

TEST(SocketI2c, StalledServerTimesOutWithinTheDeadlineAndReconnects) {  // I2C-3
  Bench b("stall");
  SocketI2cOptions opt;
  opt.timeout_ns = 50'000'000;
  auto bus = SocketI2c::connect(b.server.path(), opt);
  ASSERT_TRUE(bus.has_value());
  b.server.set_response_delay_ns(300'000'000);
  std::uint8_t v = 0;
  const std::int64_t t0 = mono_now_ns();
  const auto st = read_regs(**bus, 0x68, 0x75, {&v, 1});
  const std::int64_t dt = mono_now_ns() - t0;
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().error, I2cError::timeout);
  EXPECT_LT(dt, 150'000'000);  // deadline 50 ms (+ slack on a loaded host), not the server's 300 ms
  b.server.set_response_delay_ns(0);
  std::this_thread::sleep_for(std::chrono::milliseconds(350));     // server finishes the stale reply
  ASSERT_TRUE(read_regs(**bus, 0x68, 0x75, {&v, 1}).has_value());  // fresh connection, right answer
  EXPECT_EQ(v, 0x68);
  EXPECT_EQ((*bus)->reconnects(), 1u);
}

TEST(SocketI2c, ServerSurvivesGarbageAndServesClientsOneAfterAnother) {  // I2C-3
  Bench b("garbage");
  for (int round = 0; round < 3; ++round) {
    const int fd = raw_connect(b.server.path());
    const char junk[] = "GET / HTTP/1.1\r\n\r\n\xff\xfe";
    ASSERT_GT(::send(fd, junk, sizeof(junk), MSG_NOSIGNAL), 0);
    char c = 0;
    EXPECT_EQ(::recv(fd, &c, 1, 0), 0);  // server hangs up on a bad frame
    ::close(fd);
    const int half = raw_connect(b.server.path());  // a client that dies mid-frame
    ASSERT_EQ(::send(half, "I2\x01\x01", 4, MSG_NOSIGNAL), 4);
    ::close(half);
    auto bus = SocketI2c::connect(b.server.path(), relaxed());
    ASSERT_TRUE(bus.has_value());
    std::uint8_t who = 0;
    ASSERT_TRUE(read_regs(**bus, 0x68, 0x75, {&who, 1}).has_value()) << round;
    EXPECT_EQ(who, 0x68);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto s = b.server.stats();
  EXPECT_EQ(s.frames_bad, 3u);
  EXPECT_EQ(s.clients_accepted, 9u);
  EXPECT_GE(s.disconnects, 6u);
}

TEST(SocketI2c, ServerGoneIsADisconnectNotAHang) {  // I2C-3, I2C-15
  auto b = std::make_unique<Bench>("gone");
  auto bus = SocketI2c::connect(b->server.path(), relaxed());
  ASSERT_TRUE(bus.has_value());
  b.reset();
  std::uint8_t v = 0;
  const std::int64_t t0 = mono_now_ns();
  const auto st = read_regs(**bus, 0x68, 0x75, {&v, 1});
  ASSERT_FALSE(st.has_value());
  EXPECT_EQ(st.error().error, I2cError::disconnected);
  EXPECT_LT(mono_now_ns() - t0, 100'000'000);
  Bench again("gone");  // bench restarted on the same path: the client finds it
  ASSERT_TRUE(read_regs(**bus, 0x68, 0x75, {&v, 1}).has_value());
  EXPECT_EQ(v, 0x68);
}

}  // namespace
}  // namespace pointing::drivers::i2c
