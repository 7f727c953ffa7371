// APP-1..APP-9, APP-12: the started daemon, end to end — real process, real socket, real signals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <algorithm>

#include "tests/app/daemon_process.hpp"

namespace pointing::testing {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

TEST(Daemon, AnswersStatusWithinTwoSeconds) {
  DaemonProcess d;
  auto took = d.wait_ready(2000ms);
  ASSERT_TRUE(took) << d.stderr_text();
  auto s = d.status();
  EXPECT_EQ(s["ok"], true);
  EXPECT_EQ(s["version"], "0.1.0");
  for (const char* key :
       {"uptime_s", "state", "time_source", "gps_fix", "attitude", "target", "errors", "loop", "faults"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  // Not yet produced is null, never invented.
  EXPECT_TRUE(s["gps_fix"].is_null());
}

TEST(Daemon, LoopRunsAtConfiguredRateAndMeasuresItself) {
  DaemonProcess d("loop_rate_hz = 250\n");
  ASSERT_TRUE(d.wait_ready(2000ms)) << d.stderr_text();
  std::this_thread::sleep_for(1500ms);
  auto loop = d.status()["loop"];
  ASSERT_TRUE(loop["period"].is_object()) << loop.dump();
  // Mean-ish period: p50 within 10 % of 4 ms even on a shared VM (docs/PLATFORM.md §7: assert the
  // period, never the max latency).
  EXPECT_NEAR(loop["period"]["p50_us"].get<double>(), 4000.0, 400.0);
  EXPECT_GT(loop["ticks"].get<std::uint64_t>(), 250U);
  EXPECT_TRUE(loop.contains("overruns"));
  EXPECT_TRUE(loop["compute"]["p99_us"].is_number());
}

TEST(Daemon, MalformedAndOversizedRequestsGetErrorsWhileTheLoopKeepsItsRate) {
  DaemonProcess d;
  ASSERT_TRUE(d.wait_ready(2000ms)) << d.stderr_text();
  const auto ticks0 = d.status()["loop"]["ticks"].get<std::uint64_t>();
  const auto t0 = std::chrono::steady_clock::now();
  {
    StatusClient c(d.socket_path());
    ASSERT_TRUE(c.send_raw("this is not json\n"));
    auto r = nlohmann::json::parse(*c.read_line());
    EXPECT_EQ(r["ok"], false);
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("not a JSON object"));
    r = *c.request({{"cmd", "launch_missiles"}});
    EXPECT_EQ(r["ok"], false);
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("unknown command \"launch_missiles\""));
    r = *c.request({{"nocmd", 1}});
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("no string \"cmd\""));
    r = *c.request({{"cmd", "target"}, {"az_deg", 10}, {"el_deg", 99}});
    EXPECT_EQ(r["ok"], false);
    EXPECT_THAT(r["error"].get<std::string>(), HasSubstr("el_deg"));
  }
  {
    StatusClient c(d.socket_path());
    ASSERT_TRUE(c.send_raw(std::string(5000, 'x')));  // no newline, over 4 KiB
    auto line = c.read_line();
    ASSERT_TRUE(line);
    EXPECT_THAT(*line, HasSubstr("exceeds 4096 bytes"));
    EXPECT_TRUE(c.closed_by_peer());
  }
  {
    StatusClient c(d.socket_path());
    ASSERT_TRUE(c.send_raw(std::string(4200, ' ') + "{\"cmd\":\"status\"}\n"));
    EXPECT_THAT(*c.read_line(), HasSubstr("exceeds 4096 bytes"));
  }
  std::this_thread::sleep_for(500ms);
  auto s = d.status();
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto ticks = s["loop"]["ticks"].get<std::uint64_t>() - ticks0;
  // 200 Hz: the loop published at most ~1 s ago, so allow for that staleness, not for slowing.
  EXPECT_GT(static_cast<double>(ticks), 200.0 * (elapsed_s - 1.05)) << s["loop"].dump();
  EXPECT_GE(s["faults"]["status_socket"]["oversized"].get<int>(), 2);
  EXPECT_GE(s["faults"]["status_socket"]["bad_json"].get<int>(), 2);
  EXPECT_GE(s["faults"]["status_socket"]["unknown_command"].get<int>(), 1);
}

TEST(Daemon, BoundsClientsAndDropsFlooders) {
  // Ordinary (read-only) peers: the slots kept beyond max_clients are for peers that may command.
  DaemonProcess d("max_clients = 2\ncommand_uids = []\n");
  ASSERT_TRUE(d.wait_ready(2000ms)) << d.stderr_text();
  StatusClient a(d.socket_path()), b(d.socket_path());
  ASSERT_TRUE(a.request({{"cmd", "ping"}}));
  ASSERT_TRUE(b.request({{"cmd", "ping"}}));
  StatusClient c(d.socket_path());
  auto line = c.read_line();
  ASSERT_TRUE(line);
  EXPECT_THAT(*line, HasSubstr("too many clients (max 2)"));
  // A flooder: thousands of requests in one burst, never reading; it is dropped, others are fine.
  std::string burst;
  for (int i = 0; i < 3000; ++i) burst += "{\"cmd\":\"ping\"}\n";
  a.send_raw(burst);
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(b.request({{"cmd", "ping"}}));
  auto s = *b.request({{"cmd", "status"}});
  EXPECT_GE(s["faults"]["status_socket"]["dropped_flood"].get<int>() +
                s["faults"]["status_socket"]["dropped_slow_reader"].get<int>(),
            1);
  EXPECT_GT(s["loop"]["ticks"].get<std::uint64_t>(), 0U);
}

TEST(Daemon, SigtermExitsZeroWithinOneSecond) {
  DaemonProcess d;
  ASSERT_TRUE(d.wait_ready(2000ms)) << d.stderr_text();
  const auto t0 = std::chrono::steady_clock::now();
  auto rc = d.signal_and_wait(SIGTERM, 1000ms);
  ASSERT_TRUE(rc) << "still running 1 s after SIGTERM";
  EXPECT_EQ(*rc, 0) << d.stderr_text();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1000ms);
  EXPECT_FALSE(std::filesystem::exists(d.socket_path()));
}

TEST(Daemon, SigintAndSighup) {
  DaemonProcess d;
  ASSERT_TRUE(d.wait_ready(2000ms)) << d.stderr_text();
  ::kill(d.pid(), SIGHUP);
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(d.status()["ok"], true) << "SIGHUP must not stop the daemon";
  auto rc = d.signal_and_wait(SIGINT, 1000ms);
  ASSERT_TRUE(rc);
  EXPECT_EQ(*rc, 0);
  EXPECT_THAT(d.stderr_text(), HasSubstr("SIGHUP: reopening log files"));
}

TEST(Daemon, ReadyAndWatchdogArriveOnNotifySocket) {
  auto dir = make_temp_dir();
  const std::string notify_path = (dir / "notify.sock").string();
  int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, notify_path.c_str(), sizeof(addr.sun_path) - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  timeval tv{0, 100000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  DaemonProcess d("", "", {"NOTIFY_SOCKET=" + notify_path, "WATCHDOG_USEC=200000"});
  bool ready = false;
  int watchdogs = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 3s && !(ready && watchdogs >= 3)) {
    char buf[1024];
    ssize_t n = ::recv(fd, buf, sizeof(buf), 0);
    if (n <= 0) continue;
    std::string msg(buf, static_cast<std::size_t>(n));
    if (msg.find("READY=1") != std::string::npos) ready = true;
    if (msg.find("WATCHDOG=1") != std::string::npos) ++watchdogs;
  }
  EXPECT_TRUE(ready) << d.stderr_text();
  EXPECT_GE(watchdogs, 3);
  auto rc = d.signal_and_wait(SIGTERM, 1000ms);
  ASSERT_TRUE(rc);
  EXPECT_EQ(*rc, 0);
  ::close(fd);
  std::filesystem::remove_all(dir);
}

TEST(Daemon, MissingDevicesAreNamedAndTheDaemonRunsOn) {
  DaemonProcess d(
      "",
      "[i2c]\npath = \"/dev/i2c-77\"\n[azimuth_servo]\nport = \"/dev/ttyNOPE9\"\n"
      "[elevation_servo]\npwm_root = \"/tmp/no-such-pwm-root\"\n[gps]\ndevice = \"/dev/ttyNOGPS\"\n");
  ASSERT_TRUE(d.wait_ready(2000ms)) << d.stderr_text();
  auto dev = d.status()["devices"];
  EXPECT_THAT(dev["i2c"]["error"].get<std::string>(), HasSubstr("/dev/i2c-77"));
  EXPECT_THAT(dev["azimuth"]["error"].get<std::string>(), HasSubstr("/dev/ttyNOPE9"));
  EXPECT_THAT(dev["elevation"]["error"].get<std::string>(), HasSubstr("/tmp/no-such-pwm-root"));
  EXPECT_NE(dev["gps_link"]["state"], "connected");
  EXPECT_THAT(d.stderr_text(), HasSubstr("I2C bus /dev/i2c-77 unavailable"));
  EXPECT_EQ(d.status()["ok"], true);
  auto rc = d.signal_and_wait(SIGTERM, 1000ms);
  ASSERT_TRUE(rc);
  EXPECT_EQ(*rc, 0);
}

TEST(Daemon, BadConfigExitsOneNamingTheKey) {
  DaemonProcess d("loop_rate_hz = \"quick\"\n");
  auto rc = d.wait_exit(2000ms);
  ASSERT_TRUE(rc);
  EXPECT_EQ(*rc, 1);
  EXPECT_THAT(d.stderr_text(), HasSubstr("daemon.loop_rate_hz: expected a number, got a string (\"quick\")"));
}

TEST(Daemon, SecondInstanceRefusesALiveSocket) {
  DaemonProcess d;
  ASSERT_TRUE(d.wait_ready(2000ms));
  auto [rc, out] = run_command(bin_dir() + "/pointingd --config " + (d.dir() / "pointingd.toml").string() +
                               " --socket " + d.socket_path());
  EXPECT_EQ(rc, 1);
  EXPECT_THAT(out, HasSubstr("in use by another running daemon"));
  EXPECT_EQ(d.status()["ok"], true);
}

TEST(Cli, CheckConfigVersionHelp) {
  auto dir = make_temp_dir();
  std::ofstream(dir / "good.toml") << "[daemon]\nloop_rate_hz = 100\n";
  std::ofstream(dir / "bad.toml") << "[daemon]\nloop_rate_hz = 100\nmystery = 3\n";
  auto [ok_rc, ok_out] = run_command(bin_dir() + "/pointingd --check-config " + (dir / "good.toml").string());
  EXPECT_EQ(ok_rc, 0) << ok_out;
  auto [bad_rc, bad_out] =
      run_command(bin_dir() + "/pointingd --check-config " + (dir / "bad.toml").string());
  EXPECT_EQ(bad_rc, 1);
  EXPECT_THAT(bad_out, HasSubstr("bad.toml:3:1: daemon.mystery: unknown key"));
  auto [v_rc, v_out] = run_command(bin_dir() + "/pointingd --version");
  EXPECT_EQ(v_rc, 0);
  EXPECT_THAT(v_out, HasSubstr("pointingd 0.1.0"));
  auto [h_rc, h_out] = run_command(bin_dir() + "/pointingd --help");
  EXPECT_EQ(h_rc, 0);
  EXPECT_THAT(h_out, HasSubstr("--check-config"));
  auto [u_rc, u_out] = run_command(bin_dir() + "/pointingd --frobnicate");
  EXPECT_EQ(u_rc, 2);
  EXPECT_THAT(u_out, HasSubstr("unknown option --frobnicate"));
  std::filesystem::remove_all(dir);
}

TEST(Cli, PointingctlSaysWhenTheDaemonIsNotRunning) {
  auto [rc, out] = run_command(bin_dir() + "/pointingctl --socket /tmp/no-such-pointingd.sock status");
  EXPECT_NE(rc, 0);
  EXPECT_THAT(out, HasSubstr("pointingd is not running"));
}

TEST(Cli, PointingctlStatusSummarisesForPeople) {
  // The Sun cone off: a fixed target's acceptance must not depend on the hour the test runs at.
  DaemonProcess d("", "[sky]\noperator_sun_avoid_deg = 0\n");
  ASSERT_TRUE(d.wait_ready(2000ms));
  auto [rc, out] = run_command(bin_dir() + "/pointingctl --socket " + d.socket_path() + " status");
  EXPECT_EQ(rc, 0) << out;
  for (const char* line : {"pointingd 0.1.0, up ", "\nmode      ", "\nerror     ", "\ndevices   imu ",
                           "\ngps       ", "\nloop      ", "\nwarnings  "}) {
    EXPECT_THAT(out, HasSubstr(line)) << out;
  }
  EXPECT_TRUE(nlohmann::json::parse(out, nullptr, false).is_discarded()) << "the summary is not JSON";
  EXPECT_LT(std::count(out.begin(), out.end(), '\n'), 20) << "a summary, not every field";
}

TEST(Cli, PointingctlVersionAndEveryCommandsHelp) {
  auto [v_rc, v_out] = run_command(bin_dir() + "/pointingctl --version");
  EXPECT_EQ(v_rc, 0);
  EXPECT_THAT(v_out, HasSubstr("pointingctl 0.1.0"));
  for (const char* verb : {"status", "stow", "hold", "resume", "ping", "calibrate", "target", "sync",
                           "alignment", "raw", "sky", "magvar", "plan", "log"}) {
    auto [rc, out] = run_command(bin_dir() + "/pointingctl " + verb + " --help");
    EXPECT_EQ(rc, 0) << verb << ": " << out;
    EXPECT_THAT(out, HasSubstr(std::string("usage: pointingctl "))) << verb;
    EXPECT_THAT(out, HasSubstr(verb)) << verb;
  }
  auto [b_rc, b_out] = run_command(bin_dir() + "/pointingctl status --bogus");
  EXPECT_EQ(b_rc, 2);
  EXPECT_THAT(b_out, HasSubstr("unknown argument '--bogus'"));
}

TEST(Cli, PointingctlStatusJsonPrintsTheDaemonsJson) {
  // The Sun cone off: a fixed target's acceptance must not depend on the hour the test runs at.
  DaemonProcess d("", "[sky]\noperator_sun_avoid_deg = 0\n");
  ASSERT_TRUE(d.wait_ready(2000ms));
  auto [rc, out] = run_command(bin_dir() + "/pointingctl --socket " + d.socket_path() + " status --json");
  EXPECT_EQ(rc, 0);
  auto j = nlohmann::json::parse(out, nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << out;
  EXPECT_EQ(j["version"], "0.1.0");
  auto [trc, tout] = run_command(bin_dir() + "/pointingctl --socket " + d.socket_path() + " target 120 45");
  EXPECT_EQ(trc, 0) << tout;
}

// APP-21: the alignment answers on the socket and in status; a sync with no attitude estimate yet is
// refused naming why, and leaves no model behind.
TEST(Cli, PointingctlAlignmentAndARefusedSync) {
  DaemonProcess d;
  ASSERT_TRUE(d.wait_ready(2000ms)) << d.stderr_text();
  const std::string ctl = bin_dir() + "/pointingctl --socket " + d.socket_path();
  auto [src, sout] = run_command(ctl + " sync --az 120 --el 10 2>&1");
  EXPECT_NE(src, 0);
  EXPECT_THAT(sout, HasSubstr("no attitude estimate"));
  auto [arc, aout] = run_command(ctl + " alignment");
  EXPECT_EQ(arc, 0) << aout;
  EXPECT_THAT(aout, HasSubstr("pointing_model.json"));
  auto s = d.status();
  ASSERT_TRUE(s["alignment"].is_object()) << s.dump();
  EXPECT_EQ(s["alignment"]["syncs"], 0);
  EXPECT_TRUE(s["alignment"]["model"].is_null());
  // APP-22's state directory beside the loop's state, which stays a string.
  EXPECT_TRUE(s["state_dir"]["unsaved"].is_array()) << s.dump();
  EXPECT_TRUE(s["state"].is_string() || s["state"].is_null()) << s.dump();
  auto [crc, cout_text] = run_command(ctl + " sync --clear");
  EXPECT_EQ(crc, 0) << cout_text;
}

TEST(Install, StagesEverythingTheServiceNeeds) {
  const char* src = std::getenv("POINTING_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  auto dir = make_temp_dir();
  auto [rc, out] = run_command("DESTDIR=" + dir.string() + " POINTING_BUILD_DIR=" + bin_dir() + "/.. bash " +
                               std::string(src) + "/scripts/install.sh");
  ASSERT_EQ(rc, 0) << out;
  for (const char* f :
       {"/usr/bin/pointingd", "/usr/bin/pointingctl", "/usr/share/pointingd/WMM2025.COF",
        "/etc/pointingd/pointingd.toml", "/lib/systemd/system/pointingd.service",
        "/usr/lib/sysusers.d/pointingd.conf", "/usr/lib/tmpfiles.d/pointingd.conf",
        "/lib/udev/rules.d/99-pointingd-ftdi-latency.rules", "/lib/udev/rules.d/99-pointingd-pwm.rules"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.string() + f)) << f;
  }
  // The installed config is valid and points the WMM file where install put it.
  auto [crc, cout_] =
      run_command(bin_dir() + "/pointingd --check-config " + dir.string() + "/etc/pointingd/pointingd.toml");
  EXPECT_EQ(crc, 0) << cout_;
  std::filesystem::remove_all(dir);
}

TEST(Systemd, UnitVerifies) {
  const char* src = std::getenv("POINTING_SOURCE_DIR");
  ASSERT_NE(src, nullptr);
  if (run_command("command -v systemd-analyze").first != 0) GTEST_SKIP() << "systemd-analyze not installed";
  auto dir = make_temp_dir();
  // verify needs ExecStart to exist (docs/PLATFORM.md): check a copy pointing at /usr/bin/true.
  auto [rc0, out0] =
      run_command("sed 's#^ExecStart=/usr/bin/pointingd#ExecStart=/usr/bin/true#' " + std::string(src) +
                  "/systemd/pointingd.service > " + (dir / "pointingd.service").string());
  ASSERT_EQ(rc0, 0) << out0;
  auto [rc, out] = run_command("systemd-analyze verify --man=no " + (dir / "pointingd.service").string());
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(out.find("nknown"), std::string::npos) << out;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pointing::testing
