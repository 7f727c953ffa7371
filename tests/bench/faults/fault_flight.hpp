#pragma once
// One fault flown through the real daemon: the fake devices and the world in real time, the daemon
// a child process, one fault injected while it tracks and cleared again, the daemon's status
// polled throughout. What the flight saw becomes one row of the campaign's report
// (tests/bench/README.md, "The fault campaign").

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/bench/host/device_host.hpp"
#include "tests/bench/world/geomag.hpp"
#include "tests/bench/world/world.hpp"
#include "tests/bench/world/world_params.hpp"

namespace pointing::bench::faults {

// What a fault's actions may reach: the fakes, the daemon's process, the flight's directories.
class FlightRig {
 public:
  virtual ~FlightRig() = default;
  virtual DeviceHost& host() = 0;
  virtual pid_t daemon_pid() const = 0;
  // SIGKILL the daemon, reap it and start it again with the same arguments and state directory,
  // as systemd's Restart= would.
  virtual void kill_and_restart() = 0;
  virtual const std::filesystem::path& dir() const = 0;
  // One request line to the daemon's socket, as pointingctl sends it; its reply, or nullopt.
  virtual std::optional<std::string> request(const std::string& line) const = 0;
  std::filesystem::path logs_dir() const { return dir() / "logs"; }
  std::filesystem::path state_dir() const { return dir() / "state"; }
};

using Status = nlohmann::json;

struct FaultSpec {
  std::string name;
  std::string group;          // i2c, gps, azimuth, elevation, loop, storage, power
  std::string expected_mode;  // the documented degraded mode, in words (docs/FAULTS.md)
  // Loop states the fault must drive the daemon into (empty: none required), and those it may show
  // while the fault lasts; tracking and acquiring are always allowed.
  std::vector<std::string> required_states;
  std::vector<std::string> allowed_states;
  std::string status_field;     // the status field that names the fault
  std::string telemetry_event;  // the flight-log event that names it ("" if none is expected)
  double duration_s = 3.0;      // how long the fault lasts before it is cleared
  double recover_limit_s = 20.0;
  bool from_start = false;   // injected before the daemon starts (cleared duration_s after its start)
  bool expect_exit = false;  // the fault is a stop request: pass = the daemon exits 0 within the limit
  bool exclusive = false;    // loads the whole machine: flown with no other flight beside it
  std::function<void(FlightRig&)> setup;     // before the daemon starts
  std::function<void(FlightRig&)> inject;    // the fault begins
  std::function<void(FlightRig&)> clear;     // the fault ends (the device is back, the space freed)
  std::function<void(FlightRig&)> teardown;  // after the daemon stopped (unmounts)
  // The status shows the fault (base: the last status before the injection).
  std::function<bool(const Status& now, const Status& base)> detected;
  // The status shows the device or service healthy again (the loop's tracking is checked besides).
  std::function<bool(const Status& now, const Status& base)> recovered;
};

struct FlightOptions {
  std::filesystem::path out_dir;  // this flight's directory
  std::string daemon_path;
  std::vector<std::string> config_files;  // config/bench.toml first, then the flight's overlay
  std::filesystem::path calibration_dir;  // the unit's calibration files, copied into state/
  Scenario scenario;
  std::uint64_t seed = 1;
  WorldParams world;
  double settle_s = 4.0;              // tracking this long before the fault
  double after_s = 5.0;               // figures "after": this long once recovered
  double max_wait_tracking_s = 40.0;  // inject anyway when the daemon has not tracked by then
  double status_period_s = 0.2;
};

struct FaultResult {
  std::string scenario;
  std::string group;
  bool pass = false;
  std::string expected_mode;
  std::string observed_mode;                   // states seen while the fault lasted, in order
  std::optional<double> detect_s;              // injection → the status shows it
  std::optional<double> recover_s;             // clearing → healthy and tracking again
  std::optional<double> error_during_max_deg;  // truth, injection → recovery
  std::optional<double> error_after_rms_deg;   // truth, after_s once recovered
  std::string status_field;
  std::string telemetry_event;  // the event found in the flight log, or "" when none
  std::string why;              // what failed, empty when passed
  double flight_s = 0.0;
  nlohmann::json loop;  // the loop's figures at the end of the flight (period p99, missed periods)
};

FaultResult fly_fault(const FaultSpec& spec, const FlightOptions& options, const GeomagModel& geomag);

// A JSON value at a path "a.b.c" (null when absent), and helpers for predicates.
const Status& at(const Status& j, const std::string& dotted);
double number(const Status& j, const std::string& dotted);  // 0 when absent or not a number
bool increased(const Status& now, const Status& base, const std::string& dotted);

}  // namespace pointing::bench::faults
