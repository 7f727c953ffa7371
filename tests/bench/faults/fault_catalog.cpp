#include "tests/bench/faults/fault_catalog.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

namespace pointing::bench::faults {
namespace {

namespace fs = std::filesystem;
using drivers::i2c::I2cError;

// MX-28(2.0) Hardware Error Status bits (ROBOTIS e-Manual, MX-28(2.0) control table address 70;
// docs/HARDWARE.md §6.3).
constexpr std::uint8_t kHwInputVoltage = 1U << 0;
constexpr std::uint8_t kHwOverheating = 1U << 2;
constexpr std::uint8_t kHwOverload = 1U << 5;
// The daemon's loop period at the bench's 200 Hz (config/bench.toml).
constexpr double kLoopPeriodUs = 5000.0;
// The full disk: a tmpfs under the log directory, filled to the last byte. It must be larger than
// the logger's free-space floor (64 MiB by default, `[telemetry] free_space_floor_mb`), or the
// logger, keeping to its floor, would never write there at all and could not be seen to recover.
constexpr const char* kLogTmpfsOptions = "size=96m,mode=0755";

bool is_error(const Status& now, const std::string& device) {
  return !at(now, "devices." + device + ".error").is_null();
}
bool is_ok(const Status& now, const std::string& device) {
  return at(now, "devices." + device + ".error").is_null();
}
bool azimuth_running(const Status& now) {
  return at(now, "devices.azimuth.state") == "running" && is_ok(now, "azimuth");
}
bool fix_is_3d(const Status& now) {
  const Status& m = at(now, "gps_fix.mode");
  return m.is_string() && m != "no_fix";
}
double site_lat_deg(const Status& s) { return number(s, "sky.site.lat_deg"); }
std::string text(const Status& now, const std::string& dotted) {
  const Status& v = at(now, dotted);
  return v.is_string() ? v.get<std::string>() : std::string();
}

// A CPU hog at normal priority on every core: busy processes that spin until killed, ended with
// the campaign if it dies first.
class CpuHog {
 public:
  void start() {
    const unsigned n = 2 * std::max(1u, std::thread::hardware_concurrency());
    for (unsigned i = 0; i < n; ++i) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        volatile unsigned long spins = 0;
        for (;;) spins = spins + 1;
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  void stop() {
    for (const pid_t pid : pids_) ::kill(pid, SIGKILL);
    for (const pid_t pid : pids_) ::waitpid(pid, nullptr, 0);
    pids_.clear();
  }

 private:
  std::vector<pid_t> pids_;
};

// Fills the file system under `dir` to its last byte.
void fill_disk(const fs::path& filler) {
  const int fd = ::open(filler.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("open " + filler.string() + ": " + std::strerror(errno));
  const std::vector<char> chunk(64 * 1024, 'x');
  while (::write(fd, chunk.data(), chunk.size()) > 0) {
  }
  for (char c = 'x'; ::write(fd, &c, 1) == 1;) {
  }
  ::close(fd);
}

// The state directory as the kernel leaves a card after an ext4 error (errors=remount-ro): a
// read-only bind mount over it, which root cannot write through either.
void mount_read_only(const fs::path& dir) {
  if (::mount(dir.c_str(), dir.c_str(), nullptr, MS_BIND, nullptr) != 0 ||
      ::mount(nullptr, dir.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY, nullptr) != 0) {
    throw std::runtime_error("read-only bind mount on " + dir.string() + ": " + std::strerror(errno) +
                             " (the state-directory fault needs root)");
  }
}

// An operator's sync on where the estimate points now: a heading model of (nearly) zero, so the
// flight's pointing is unchanged, and a file the state directory must store.
void sync_where_it_points(FlightRig& r) {
  const auto reply = r.request(R"({"cmd":"status"})");
  if (!reply) throw std::runtime_error("no status to sync on");
  const nlohmann::json s = nlohmann::json::parse(*reply);
  const nlohmann::json request{{"cmd", "sync"},
                               {"az_deg", number(s, "attitude.boresight_az_deg")},
                               {"el_deg", number(s, "attitude.boresight_el_deg")},
                               {"model", "heading"}};
  if (!r.request(request.dump())) throw std::runtime_error("the sync went unanswered");
}

void mount_tmpfs(const fs::path& dir) {
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, kLogTmpfsOptions) != 0)
    throw std::runtime_error("mount tmpfs on " + dir.string() + ": " + std::strerror(errno) +
                             " (the disk-full fault needs root)");
}

// The faults below hold the daemon's status as its field names are (daemon/app/*.cpp status()).
void add_i2c(std::vector<FaultSpec>& out) {
  out.push_back({.name = "i2c_eio_burst",
                 .group = "i2c",
                 .expected_mode = "IMU and magnetometer reads fail: the estimate coasts, the loop holds; "
                                  "chips re-probed with back-off, tracking resumes when the bus answers",
                 .allowed_states = {"hold"},
                 .status_field = "devices.imu.counters.bus_error",
                 .telemetry_event = "device_fault: imu",
                 .duration_s = 2.0,
                 .inject = [](FlightRig& r) { r.host().i2c_bus().fail_all(I2cError::io_error, EIO); },
                 .clear = [](FlightRig& r) { r.host().i2c_bus().fail_all(I2cError::none, 0); },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return increased(n, b, "devices.imu.counters.bus_error") || is_error(n, "imu");
                     },
                 .recovered = [](const Status& n,
                                 const Status&) { return is_ok(n, "imu") && is_ok(n, "magnetometer"); }});
  out.push_back({.name = "i2c_nack_burst",
                 .group = "i2c",
                 .expected_mode = "as an EIO burst: NACKs counted, the loop holds, chips re-probed",
                 .allowed_states = {"hold"},
                 .status_field = "devices.imu.counters.nack",
                 .telemetry_event = "device_fault: imu",
                 .duration_s = 1.0,
                 .inject = [](FlightRig& r) { r.host().i2c_bus().fail_all(I2cError::nack, EREMOTEIO); },
                 .clear = [](FlightRig& r) { r.host().i2c_bus().fail_all(I2cError::none, 0); },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return increased(n, b, "devices.imu.counters.nack") || is_error(n, "imu");
                     },
                 .recovered = [](const Status& n,
                                 const Status&) { return is_ok(n, "imu") && is_ok(n, "magnetometer"); }});
  out.push_back({.name = "imu_silent_10s",
                 .group = "i2c",
                 .expected_mode = "no IMU: the loop holds the joints; the MPU-9150 re-probed with back-off "
                                  "and re-configured when it answers",
                 .required_states = {"hold"},
                 .allowed_states = {"hold"},
                 .status_field = "devices.imu.error",
                 .telemetry_event = "device_fault: imu",
                 .duration_s = 10.0,
                 .inject = [](FlightRig& r) { r.host().mpu().set_unresponsive(true); },
                 .clear = [](FlightRig& r) { r.host().mpu().set_unresponsive(false); },
                 .detected = [](const Status& n, const Status&) { return is_error(n, "imu"); },
                 .recovered = [](const Status& n, const Status&) { return is_ok(n, "imu"); }});
  out.push_back({.name = "hmc5883l_brownout",
                 .group = "i2c",
                 .expected_mode = "registers back to power-on values: the configuration check finds it and "
                                  "re-configures the chip; heading on the gyro meanwhile",
                 .status_field = "devices.magnetometer.counters.reconfigures",
                 .duration_s = 0.5,
                 .inject = [](FlightRig& r) { r.host().hmc().brown_out(); },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return increased(n, b, "devices.magnetometer.counters.reconfigures") ||
                              increased(n, b, "devices.magnetometer.counters.bad_register");
                     },
                 .recovered =
                     [](const Status& n, const Status& b) {
                       return is_ok(n, "magnetometer") &&
                              increased(n, b, "devices.magnetometer.counters.samples");
                     }});
  out.push_back({.name = "mpu9150_brownout",
                 .group = "i2c",
                 .expected_mode = "registers back to power-on values (asleep): re-configured on the check",
                 .allowed_states = {"hold"},
                 .status_field = "devices.imu.counters.reconfigures",
                 .duration_s = 0.5,
                 .inject = [](FlightRig& r) { r.host().mpu().brown_out(); },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return increased(n, b, "devices.imu.counters.reconfigures") ||
                              increased(n, b, "devices.imu.counters.bad_register");
                     },
                 .recovered = [](const Status& n, const Status&) { return is_ok(n, "imu"); }});
  out.push_back({.name = "imu_stuck",
                 .group = "i2c",
                 .expected_mode = "identical samples: the MPU-9150 driver calls it stuck, resets and "
                                  "re-configures the chip; the loop holds meanwhile",
                 .allowed_states = {"hold"},
                 .status_field = "devices.imu.counters.stuck",
                 .telemetry_event = "",
                 .duration_s = 3.0,
                 .inject = [](FlightRig& r) { r.host().input_faults().imu_stuck = true; },
                 .clear = [](FlightRig& r) { r.host().input_faults().imu_stuck = false; },
                 .detected = [](const Status& n,
                                const Status& b) { return increased(n, b, "devices.imu.counters.stuck"); },
                 .recovered = [](const Status& n, const Status&) { return is_ok(n, "imu"); }});
  out.push_back(
      {.name = "magnetometer_saturated",
       .group = "i2c",
       .expected_mode = "overflow reads (-4096) flagged and not fused: heading on the gyro",
       .status_field = "devices.magnetometer.counters.overflow",
       .duration_s = 3.0,
       .inject = [](FlightRig& r) { r.host().input_faults().mag_saturated = true; },
       .clear = [](FlightRig& r) { r.host().input_faults().mag_saturated = false; },
       .detected = [](const Status& n,
                      const Status& b) { return increased(n, b, "devices.magnetometer.counters.overflow"); },
       .recovered = [](const Status& n, const Status&) { return is_ok(n, "magnetometer"); }});
  out.push_back({.name = "nan_inf_samples",
                 .group = "i2c",
                 .expected_mode = "zero-length accelerometer and field vectors (which would normalise to "
                                  "NaN) rejected by the estimator: attitude stays finite, gyro-only",
                 .allowed_states = {"hold"},
                 .status_field = "attitude.accel_rejected",
                 .duration_s = 2.0,
                 .inject = [](FlightRig& r) { r.host().input_faults().zero_vectors = true; },
                 .clear = [](FlightRig& r) { r.host().input_faults().zero_vectors = false; },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return increased(n, b, "attitude.accel_rejected") ||
                              increased(n, b, "attitude.mag_rejected");
                     },
                 .recovered =
                     [](const Status& n, const Status&) {
                       return at(n, "attitude.boresight_az_deg").is_number() &&
                              at(n, "attitude.boresight_el_deg").is_number();
                     }});
}

void add_gps(std::vector<FaultSpec>& out, const CatalogOptions& o) {
  out.push_back({.name = "gps_no_fix_at_start",
                 .group = "gps",
                 .expected_mode = "no GPS time: the launch site from the config and the system clock, "
                                  "flagged (utc_source system_clock_fallback); GPS taken at its first fix",
                 .allowed_states = {"init", "calibrating"},
                 .status_field = "time_source",
                 .duration_s = o.long_outages ? 300.0 : 30.0,
                 .recover_limit_s = 30.0,
                 .from_start = true,
                 .inject = [](FlightRig& r) { r.host().input_faults().gps_no_fix = true; },
                 .clear = [](FlightRig& r) { r.host().input_faults().gps_no_fix = false; },
                 .detected = [](const Status& n,
                                const Status&) { return text(n, "time_source") == "system_clock_fallback"; },
                 .recovered = [](const Status& n,
                                 const Status&) { return text(n, "time_source") == "gps" && fix_is_3d(n); }});
  out.push_back({.name = "gps_fix_lost",
                 .group = "gps",
                 .expected_mode =
                     "the last fix's place; UTC from the receiver's clock while its RMC carries one "
                     "(status V), else carried on the monotonic clock (holdover)",
                 .status_field = "gps_fix.mode",
                 .duration_s = o.long_outages ? 600.0 : 30.0,
                 .inject = [](FlightRig& r) { r.host().input_faults().gps_no_fix = true; },
                 .clear = [](FlightRig& r) { r.host().input_faults().gps_no_fix = false; },
                 .detected = [](const Status& n, const Status&) { return !fix_is_3d(n); },
                 .recovered = [](const Status& n,
                                 const Status&) { return text(n, "time_source") == "gps" && fix_is_3d(n); }});
  out.push_back({.name = "gps_jump_1km",
                 .group = "gps",
                 .expected_mode = "taken as reported: 1 km moves a sky target by under 0.01 deg "
                                  "(the Sun's parallax is 8.8 arcsec); the site follows the fix back",
                 .status_field = "sky.site.lat_deg",
                 .duration_s = 5.0,
                 .inject = [](FlightRig& r) { r.host().input_faults().gps_north_offset_m = 1000.0; },
                 .clear = [](FlightRig& r) { r.host().input_faults().gps_north_offset_m = 0.0; },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return site_lat_deg(n) - site_lat_deg(b) > 0.005;  // 1 km is 0.009 deg
                     },
                 .recovered =
                     [](const Status& n, const Status& b) {
                       return std::abs(site_lat_deg(n) - site_lat_deg(b)) < 0.003;  // the drift moves it too
                     }});
  struct Stream {
    const char* name;
    GpsStream stream;
    const char* counter;
    const char* mode;
  };
  const Stream streams[] = {
      {"gps_garbage", GpsStream::garbage, "devices.gps_link.framer.garbage_bytes",
       "line noise between sentences counted and skipped; the fixes go on"},
      {"gps_partial_sentences", GpsStream::partial, "devices.gps_link.framer.truncated",
       "every sentence cut short: counted and dropped, holdover until whole ones come"},
      {"gps_over_long_sentence", GpsStream::over_long, "devices.gps_link.framer.too_long",
       "a 300-character sentence dropped whole; the fixes go on"},
      {"gps_wrong_baud", GpsStream::wrong_baud, "devices.gps_link.framer.garbage_bytes",
       "bytes at the wrong baud never frame a sentence: counted, holdover until the rate is right"},
  };
  for (const Stream& s : streams) {
    const std::string counter = s.counter;
    const GpsStream stream = s.stream;
    out.push_back(
        {.name = s.name,
         .group = "gps",
         .expected_mode = s.mode,
         .status_field = counter,
         .duration_s = 5.0,
         .inject = [stream](FlightRig& r) { r.host().input_faults().gps_stream = stream; },
         .clear = [](FlightRig& r) { r.host().input_faults().gps_stream = GpsStream::normal; },
         .detected = [counter](const Status& n, const Status& b) { return increased(n, b, counter); },
         .recovered =
             [](const Status& n, const Status& b) {
               return increased(n, b, "devices.gps_link.fixes") && text(n, "time_source") == "gps";
             }});
  }
  out.push_back(
      {.name = "gps_utc_jump_1h",
       .group = "gps",
       .expected_mode = "a GPS time 1 h off the held time rejected (counted): holdover until the "
                        "receiver agrees again, or the new time holds for 30 s",
       .status_field = "sky.utc_jumps_rejected",
       .duration_s = 10.0,
       .inject = [](FlightRig& r) { r.host().input_faults().gps_utc_offset_ns = 3'600'000'000'000LL; },
       .clear = [](FlightRig& r) { r.host().input_faults().gps_utc_offset_ns = 0; },
       .detected = [](const Status& n, const Status& b) { return increased(n, b, "sky.utc_jumps_rejected"); },
       .recovered = [](const Status& n, const Status&) { return text(n, "time_source") == "gps"; }});
  out.push_back({.name = "gps_unplugged",
                 .group = "gps",
                 .expected_mode = "the serial port reads EIO: closed, re-opened with back-off; holdover",
                 .status_field = "devices.gps_link.state",
                 .duration_s = 3.0,
                 .inject = [](FlightRig& r) { r.host().gps().hang_up(); },
                 .clear = [](FlightRig& r) { r.host().gps().reopen(); },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return increased(n, b, "devices.gps_link.disconnects") ||
                              text(n, "devices.gps_link.state") != "connected";
                     },
                 .recovered =
                     [](const Status& n, const Status& b) {
                       return text(n, "devices.gps_link.state") == "connected" &&
                              increased(n, b, "devices.gps_link.connects") && text(n, "time_source") == "gps";
                     }});
}

void add_azimuth(std::vector<FaultSpec>& out) {
  out.push_back(
      {.name = "servo_timeouts",
       .group = "azimuth",
       .expected_mode = "replies time out: counted; the link is lost after repeated misses and "
                        "the servo re-probed; the loop holds without servo state",
       .allowed_states = {"hold"},
       .status_field = "devices.azimuth.attempt_timeouts",
       .duration_s = 1.0,
       .inject = [](FlightRig& r) { r.host().mx28().set_silent(true); },
       .clear = [](FlightRig& r) { r.host().mx28().set_silent(false); },
       .detected = [](const Status& n,
                      const Status& b) { return increased(n, b, "devices.azimuth.attempt_timeouts"); },
       .recovered = [](const Status& n, const Status&) { return azimuth_running(n); }});
  out.push_back({.name = "servo_checksum_errors",
                 .group = "azimuth",
                 .expected_mode = "corrupt replies rejected by the CRC: counted, the cycle retried",
                 .allowed_states = {"hold"},
                 .status_field = "devices.azimuth.bus_failures",
                 .duration_s = 2.0,
                 .inject = [](FlightRig& r) { r.host().mx28().corrupt_next_replies(300); },
                 .clear = [](FlightRig& r) { r.host().mx28().corrupt_next_replies(0); },
                 .detected =
                     [](const Status& n, const Status& b) {
                       return increased(n, b, "devices.azimuth.bus_failures") ||
                              increased(n, b, "devices.azimuth.cycle_failures");
                     },
                 .recovered = [](const Status& n, const Status&) { return azimuth_running(n); }});
  struct Bit {
    const char* name;
    std::uint8_t bit;
  };
  for (const Bit hw : {Bit{"servo_overload", kHwOverload}, Bit{"servo_overheating", kHwOverheating},
                       Bit{"servo_input_voltage", kHwInputVoltage}}) {
    const std::uint8_t bit = hw.bit;
    out.push_back({.name = hw.name,
                   .group = "azimuth",
                   .expected_mode = "the servo's alert read and its Hardware Error Status counted and shown; "
                                    "the axis holds while it lasts, and resumes when the servo clears it",
                   .allowed_states = {"hold"},
                   .status_field = "devices.azimuth.error_bits",
                   .duration_s = 3.0,
                   .inject = [bit](FlightRig& r) { r.host().mx28().set_hardware_error(bit); },
                   .clear = [](FlightRig& r) { r.host().mx28().set_hardware_error(0); },
                   .detected =
                       [](const Status& n, const Status& b) {
                         return number(n, "devices.azimuth.error_bits") != 0 ||
                                increased(n, b, "devices.azimuth.status_with_error");
                       },
                   .recovered =
                       [](const Status& n, const Status&) {
                         return azimuth_running(n) && number(n, "devices.azimuth.error_bits") == 0;
                       }});
  }
  out.push_back({.name = "servo_unplugged",
                 .group = "azimuth",
                 .expected_mode = "the port reads EIO: link lost, the loop holds; the port re-opened and "
                                  "the servo re-probed and re-configured (torque, mode, gains) with back-off",
                 .required_states = {"hold"},
                 .allowed_states = {"hold"},
                 .status_field = "devices.azimuth.state",
                 .telemetry_event = "device_fault: azimuth",
                 .duration_s = 3.0,
                 .inject = [](FlightRig& r) { r.host().unplug_mx28(); },
                 .clear = [](FlightRig& r) { r.host().plug_in_mx28(); },
                 .detected = [](const Status& n, const Status&) { return !azimuth_running(n); },
                 .recovered =
                     [](const Status& n, const Status& b) {
                       return azimuth_running(n) && at(n, "devices.azimuth.torque_on") == true &&
                              increased(n, b, "devices.azimuth.start_ups");
                     }});
  out.push_back({.name = "sigterm_while_unplugged",
                 .group = "azimuth",
                 .expected_mode = "SIGTERM while the servo is unplugged: the daemon stops at once, exit 0",
                 .status_field = "exit status",
                 .duration_s = 1.0,
                 .recover_limit_s = 5.0,
                 .expect_exit = true,
                 .inject =
                     [](FlightRig& r) {
                       r.host().unplug_mx28();
                       std::this_thread::sleep_for(std::chrono::milliseconds(300));  // while it retries
                       ::kill(r.daemon_pid(), SIGTERM);
                     },
                 .detected = [](const Status&, const Status&) { return true; },
                 .recovered = [](const Status&, const Status&) { return true; }});
}

void add_loop_storage_power(std::vector<FaultSpec>& out) {
  out.push_back(
      {.name = "sigstop_2s",
       .group = "loop",
       .expected_mode = "the whole process stopped 2 s: on SIGCONT the watchdog counts the "
                        "stall (the systemd stroke was withheld), the servo's stale command stops "
                        "the axis, tracking resumes",
       .allowed_states = {"hold"},
       .status_field = "loop.missed_periods",
       .duration_s = 2.0,
       .inject = [](FlightRig& r) { ::kill(r.daemon_pid(), SIGSTOP); },
       .clear = [](FlightRig& r) { ::kill(r.daemon_pid(), SIGCONT); },
       .detected =
           [](const Status& n, const Status& b) {
             return increased(n, b, "health.threads.rt_loop.stalls") ||
                    number(n, "loop.missed_periods") - number(b, "loop.missed_periods") > 200;
           },
       .recovered = [](const Status& n, const Status&) { return at(n, "health.healthy") == true; }});
  auto hog = std::make_shared<CpuHog>();
  out.push_back(
      {.name = "cpu_hog",
       .group = "loop",
       .expected_mode = "busy processes at normal priority on every core: the SCHED_FIFO loop "
                        "keeps its rate (period p99 within 20 %), its lateness shows the load",
       .status_field = "loop.period.p99_us",
       .duration_s = 8.0,
       .exclusive = true,
       .inject = [hog](FlightRig&) { hog->start(); },
       .clear = [hog](FlightRig&) { hog->stop(); },
       .detected =
           [](const Status& n, const Status& b) {
             return increased(n, b, "loop.ticks") && number(n, "loop.period.p99_us") < 1.2 * kLoopPeriodUs;
           },
       .recovered = [](const Status& n,
                       const Status&) { return number(n, "loop.period.p99_us") < 1.2 * kLoopPeriodUs; }});
  out.back().teardown = [hog](FlightRig&) { hog->stop(); };
  out.push_back(
      {.name = "disk_full",
       .group = "storage",
       .expected_mode = "writes fail (ENOSPC): the logger degrades, counts and discards records, "
                        "the loop flies on; logging resumes when space returns",
       .status_field = "telemetry.degraded",
       .telemetry_event = "log_resumed",
       .duration_s = 4.0,
       .setup = [](FlightRig& r) { mount_tmpfs(r.logs_dir()); },
       .inject = [](FlightRig& r) { fill_disk(r.logs_dir() / "filler"); },
       .clear = [](FlightRig& r) { fs::remove(r.logs_dir() / "filler"); },
       .teardown =
           [](FlightRig& r) {
             // Keep the flight's logs: copy them off the tmpfs before it goes.
             const fs::path keep = r.dir() / "logs-kept";
             fs::create_directories(keep);
             for (const auto& e : fs::directory_iterator(r.logs_dir()))
               fs::copy(e.path(), keep / e.path().filename(), fs::copy_options::overwrite_existing);
             ::umount2(r.logs_dir().c_str(), MNT_DETACH);
             for (const auto& e : fs::directory_iterator(keep))
               fs::copy(e.path(), r.logs_dir() / e.path().filename(), fs::copy_options::overwrite_existing);
             fs::remove_all(keep);
           },
       .detected =
           [](const Status& n, const Status& b) {
             return at(n, "telemetry.degraded") == true || increased(n, b, "telemetry.io_errors");
           },
       .recovered =
           [](const Status& n, const Status& b) {
             return at(n, "telemetry.degraded") == false && increased(n, b, "telemetry.records_written");
           }});
  out.push_back(
      {.name = "log_dir_removed",
       .group = "storage",
       .expected_mode = "the log directory deleted under the logger: the next file cannot be "
                        "made; the logger degrades, re-creates the directory and resumes",
       .status_field = "telemetry.degraded",
       .telemetry_event = "log_resumed",
       .duration_s = 3.0,
       .inject = [](FlightRig& r) { fs::remove_all(r.logs_dir()); },
       .detected =
           [](const Status& n, const Status& b) {
             return at(n, "telemetry.degraded") == true || increased(n, b, "telemetry.io_errors") ||
                    increased(n, b, "telemetry.files_created");
           },
       .recovered = [](const Status& n, const Status&) { return at(n, "telemetry.degraded") == false; }});
  out.push_back(
      {.name = "state_dir_read_only",
       .group = "storage",
       .expected_mode = "the state directory turns read-only and an operator's sync must be stored: "
                        "the model is applied, kept in memory and named unsaved; stored once the "
                        "directory takes writes again",
       .status_field = "state_dir.unsaved",
       .duration_s = 4.0,
       .inject =
           [](FlightRig& r) {
             mount_read_only(r.state_dir());
             sync_where_it_points(r);
           },
       .clear = [](FlightRig& r) { ::umount2(r.state_dir().c_str(), MNT_DETACH); },
       .teardown = [](FlightRig& r) { ::umount2(r.state_dir().c_str(), MNT_DETACH); },
       .detected = [](const Status& n, const Status&) { return !at(n, "state_dir.unsaved").empty(); },
       .recovered =
           [](const Status& n, const Status&) {
             return at(n, "state_dir.unsaved").is_array() && at(n, "state_dir.unsaved").empty() &&
                    number(n, "alignment.syncs") >= 1;
           }});
  out.push_back(
      {.name = "kill9_restart",
       .group = "power",
       .expected_mode = "SIGKILL and a restart (systemd Restart=): calibrations from the state "
                        "directory, the plan from the clock, the gyro bias captured again; "
                        "pointing re-acquired",
       .allowed_states = {"calibrating", "init", "hold", "?"},
       .status_field = "pid",
       .duration_s = 0.0,
       .recover_limit_s = 40.0,
       .inject = [](FlightRig& r) { r.kill_and_restart(); },
       // A new pid, not a shorter uptime: the restarted daemon may reach tracking at a
       // greater uptime than the killed one had, when its start-up took longer.
       .detected = [](const Status& n, const Status& b) { return number(n, "pid") != number(b, "pid"); },
       .recovered =
           [](const Status& n, const Status& b) {
             return number(n, "pid") != number(b, "pid") &&
                    !at(n, "calibration_service.magnetometer").is_null() ==
                        !at(b, "calibration_service.magnetometer").is_null() &&
                    !at(n, "accel_calibration_service.accelerometer").is_null() ==
                        !at(b, "accel_calibration_service.accelerometer").is_null();
           }});
}

}  // namespace

std::vector<FaultSpec> fault_catalog(const CatalogOptions& options) {
  std::vector<FaultSpec> out;
  add_i2c(out);
  add_gps(out, options);
  add_azimuth(out);
  add_loop_storage_power(out);
  return out;
}

}  // namespace pointing::bench::faults
