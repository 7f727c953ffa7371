#include "tests/bench/faults/fault_flight.hpp"

#include <signal.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "daemon/common/mono_clock.hpp"
#include "tests/bench/host/daemon_process.hpp"

namespace pointing::bench::faults {
namespace {

namespace fs = std::filesystem;

// The base fades in over this long once the daemon's start-up gyro capture is over.
constexpr double kMotionRampS = 3.0;
// Truth is sampled for the figures at 100 Hz.
constexpr double kTruthPeriodS = 0.01;
// How often the daemon's process is checked for an exit of its own.
constexpr double kExitCheckPeriodS = 0.1;
// A status request that takes longer than this counts as no answer.
constexpr int kStatusTimeoutMs = 300;
// A command may store a state file (fsync on the card) before it answers.
constexpr int kRequestTimeoutMs = 2000;

// The flight-log event codes (daemon/telemetry/records.hpp), named as the journal names them.
std::string event_name(int code) {
  switch (code) {
    case 1:
      return "state_change";
    case 2:
      return "fault";
    case 3:
      return "calibration";
    case 4:
      return "device_fault";
    case 5:
      return "device_recovered";
    case 100:
      return "log_dropout";
    case 101:
      return "log_degraded";
    case 102:
      return "log_resumed";
    case 103:
      return "log_rotated";
    default:
      return fmt::format("event {}", code);
  }
}

void sleep_until(std::int64_t t_mono_ns) {
  const timespec ts = ns_to_timespec(t_mono_ns);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

struct StatusSample {
  double t_s;
  Status status;
};

// Polls the daemon's status socket on its own thread, so the world's 1 kHz loop never waits on it.
class StatusPoller {
 public:
  StatusPoller(std::string socket, std::int64_t t0_ns, double period_s)
      : socket_(std::move(socket)), t0_ns_(t0_ns), period_s_(period_s), thread_([this] { run(); }) {}
  ~StatusPoller() {
    running_ = false;
    thread_.join();
  }
  std::vector<StatusSample> take_new() {
    std::lock_guard lk(m_);
    std::vector<StatusSample> out;
    out.swap(fresh_);
    return out;
  }

 private:
  void run() {
    while (running_) {
      const std::int64_t next = mono_now_ns() + static_cast<std::int64_t>(period_s_ * 1e9);
      if (auto reply = status_request(socket_, R"({"cmd":"status"})", kStatusTimeoutMs)) {
        auto j = nlohmann::json::parse(*reply, nullptr, false);
        if (j.is_object()) {
          const double t_s = static_cast<double>(mono_now_ns() - t0_ns_) * 1e-9;
          std::lock_guard lk(m_);
          fresh_.push_back({t_s, std::move(j)});
        }
      }
      if (mono_now_ns() < next) sleep_until(next);
    }
  }
  std::string socket_;
  std::int64_t t0_ns_;
  double period_s_;
  std::atomic<bool> running_{true};
  std::mutex m_;
  std::vector<StatusSample> fresh_;
  std::thread thread_;
};

class Rig final : public FlightRig {
 public:
  Rig(DeviceHost& host, std::vector<std::string> argv, fs::path dir, std::string socket)
      : host_(host), argv_(std::move(argv)), dir_(std::move(dir)), socket_(std::move(socket)) {}
  DeviceHost& host() override { return host_; }
  pid_t daemon_pid() const override { return daemon_ ? daemon_->pid() : -1; }
  const fs::path& dir() const override { return dir_; }
  std::optional<std::string> request(const std::string& line) const override {
    return status_request(socket_, line, kRequestTimeoutMs);
  }
  void start() {
    ++starts_;
    const fs::path log = dir_ / (starts_ == 1 ? "daemon.log" : fmt::format("daemon-{}.log", starts_));
    daemon_ = std::make_unique<DaemonProcess>(argv_, dir_.string(), log.string());
  }
  void kill_and_restart() override {
    ::kill(daemon_->pid(), SIGKILL);
    daemon_->wait();
    start();
  }
  DaemonProcess& daemon() { return *daemon_; }
  int starts() const { return starts_; }

 private:
  DeviceHost& host_;
  std::vector<std::string> argv_;
  fs::path dir_;
  std::string socket_;
  std::unique_ptr<DaemonProcess> daemon_;
  int starts_ = 0;
};

std::string state_of(const Status& s) {
  const auto it = s.find("state");
  return it != s.end() && it->is_string() ? it->get<std::string>() : std::string("?");
}

// The first flight-log event at or after t_from_mono_ns whose "name: text" contains `want`.
std::string find_event(const fs::path& exporter, const fs::path& dir, const std::string& want,
                       std::int64_t t_from_mono_ns) {
  if (want.empty()) return {};
  std::vector<std::string> argv{exporter.string(), "log", "export"};
  // A daemon that never made its removed log directory again leaves none: no event, not an error.
  std::error_code ec;
  for (fs::directory_iterator it(dir / "logs", ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().extension() == ".ptlm") argv.push_back(it->path().string());
  }
  if (argv.size() == 3) return {};
  argv.push_back("--json");
  const fs::path out = dir / "events.jsonl";
  try {
    DaemonProcess(argv, dir.string(), out.string()).wait();
  } catch (const std::exception&) {
    return {};
  }
  std::ifstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.find("\"kind\":\"event\"") == std::string::npos) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || j.value("t_mono_ns", std::int64_t{0}) < t_from_mono_ns) continue;
    const std::string named =
        event_name(j.value("event.code", 0)) + ": " + j.value("event.text", std::string());
    if (named.find(want) != std::string::npos) return named;
  }
  return {};
}

double rms(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double s = 0.0;
  for (const double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

}  // namespace

const Status& at(const Status& j, const std::string& dotted) {
  static const Status kNull;
  const Status* cur = &j;
  std::stringstream ss(dotted);
  for (std::string key; std::getline(ss, key, '.');) {
    if (!cur->is_object()) return kNull;
    const auto it = cur->find(key);
    if (it == cur->end()) return kNull;
    cur = &*it;
  }
  return *cur;
}

double number(const Status& j, const std::string& dotted) {
  const Status& v = at(j, dotted);
  return v.is_number() ? v.get<double>() : 0.0;
}

bool increased(const Status& now, const Status& base, const std::string& dotted) {
  return number(now, dotted) > number(base, dotted);
}

FaultResult fly_fault(const FaultSpec& spec, const FlightOptions& o, const GeomagModel& geomag) {
  FaultResult r;
  r.scenario = spec.name;
  r.group = spec.group;
  r.expected_mode = spec.expected_mode;
  r.status_field = spec.status_field;
  fs::remove_all(o.out_dir);
  fs::create_directories(o.out_dir / "logs");
  fs::create_directories(o.out_dir / "state");
  if (!o.calibration_dir.empty() && fs::exists(o.calibration_dir)) {
    for (const auto& e : fs::directory_iterator(o.calibration_dir)) {
      if (e.path().extension() == ".json") fs::copy_file(e.path(), o.out_dir / "state" / e.path().filename());
    }
  }
  DeviceHostOptions ho;
  ho.out_dir = o.out_dir;
  ho.seed = o.seed;
  ho.world = o.world;
  DeviceHost host(ho);
  World world(o.scenario, o.seed, o.world, geomag);
  world.hold_base_still();  // still for the daemon's start-up gyro capture

  const fs::path sock = o.out_dir / "status.sock";
  std::vector<std::string> argv{o.daemon_path};
  for (const std::string& c : o.config_files) argv.insert(argv.end(), {"--config", c});
  argv.insert(argv.end(), {"--socket", sock.string(), "--log-dir", (o.out_dir / "logs").string(),
                           "--state-dir", (o.out_dir / "state").string()});
  Rig rig(host, argv, o.out_dir, sock.string());
  if (spec.setup) spec.setup(rig);

  const std::int64_t t0 = mono_now_ns();
  auto t_now_s = [t0] { return static_cast<double>(mono_now_ns() - t0) * 1e-9; };
  std::optional<double> t_inject, t_clear, t_recovered, t_tracking;
  std::int64_t t_inject_mono_ns = 0;
  if (spec.from_start) {
    spec.inject(rig);
    t_inject = 0.0;
    t_inject_mono_ns = t0;
  }
  rig.start();
  StatusPoller poller(sock.string(), t0, o.status_period_s);

  Status base = Status::object();
  Status last = Status::object();
  std::vector<std::string> states_seen;
  std::vector<std::pair<double, double>> truth_error;  // (t_s, deg)
  bool released = false;
  double next_truth_s = 0.0;
  double next_exit_check_s = 0.0;
  std::optional<DaemonExit> exited;
  double end_s = 1e9;
  const auto step_ns = static_cast<std::int64_t>(world.dt_s() * 1e9);
  for (std::int64_t k = 0;; ++k) {
    const std::int64_t due = t0 + k * step_ns;
    if (mono_now_ns() < due) sleep_until(due);
    host.actuate(world);
    world.step();
    host.feed(world);
    const double t_s = world.truth().t_s;
    if (t_s >= next_truth_s) {
      next_truth_s += kTruthPeriodS;
      truth_error.emplace_back(t_s, world.truth().error_deg);
    }
    if (t_s >= end_s) break;
    if (t_s >= next_exit_check_s) {
      next_exit_check_s += kExitCheckPeriodS;
      if (auto e = rig.daemon().poll()) {
        exited = e;
        if (spec.expect_exit && t_inject) {
          r.recover_s = t_now_s() - *t_inject;  // for a stop request: how long the stop took
          if (e->exit_status == 0) {
            r.observed_mode = "exited 0";
          } else {
            r.why = fmt::format("exited with status {} signal {}", e->exit_status.value_or(-1),
                                e->signal.value_or(0));
          }
        } else {
          r.why = fmt::format("the daemon exited at t = {:.1f} s (status {}, signal {})", t_s,
                              e->exit_status.value_or(-1), e->signal.value_or(0));
        }
        break;
      }
    }
    for (auto& sample : poller.take_new()) {
      const Status& s = sample.status;
      const std::string state = state_of(s);
      if (!released && state != "calibrating" && state != "?") {
        world.release_base(kMotionRampS);
        released = true;
      }
      if (released && !t_tracking && state == "tracking" && sample.t_s > kMotionRampS)
        t_tracking = sample.t_s;
      if (t_inject && !t_recovered) {
        if (states_seen.empty() || states_seen.back() != state) states_seen.push_back(state);
        if (!r.detect_s && sample.t_s >= *t_inject && spec.detected(s, base))
          r.detect_s = sample.t_s - *t_inject;
      }
      if (t_clear && !t_recovered && state == "tracking" && spec.recovered(s, base)) {
        t_recovered = sample.t_s;
        end_s = std::min(end_s, sample.t_s + o.after_s);
      }
      last = s;
      if (!t_inject) base = s;
    }
    const double now_s = t_now_s();
    if (!t_inject && ((t_tracking && now_s >= *t_tracking + o.settle_s) || now_s >= o.max_wait_tracking_s)) {
      if (!t_tracking) r.why = "never tracked before the fault";
      t_inject = now_s;
      t_inject_mono_ns = mono_now_ns();
      spec.inject(rig);
    }
    if (t_inject && !t_clear && now_s >= *t_inject + spec.duration_s) {
      if (spec.clear) spec.clear(rig);
      t_clear = now_s;
      end_s = std::min(end_s, now_s + spec.recover_limit_s);
    }
  }
  const double flight_end_s = t_now_s();
  r.flight_s = flight_end_s;
  if (!exited) rig.daemon().stop(3.0);
  if (spec.teardown) spec.teardown(rig);

  // Figures from truth: the worst error from the injection to the recovery, the RMS after it.
  std::vector<double> after;
  double during_max = 0.0;
  bool any_during = false;
  for (const auto& [t, e] : truth_error) {
    if (t_inject && t >= *t_inject && (!t_recovered || t <= *t_recovered)) {
      during_max = std::max(during_max, e);
      any_during = true;
    }
    if (t_recovered && t > *t_recovered) after.push_back(e);
  }
  if (any_during) r.error_during_max_deg = during_max;
  if (!after.empty()) r.error_after_rms_deg = rms(after);
  if (t_recovered && t_clear) r.recover_s = *t_recovered - *t_clear;
  if (!spec.expect_exit) {
    std::string joined;
    for (const auto& s : states_seen) joined += (joined.empty() ? "" : " > ") + s;
    r.observed_mode = joined;
  }
  r.loop = {{"period_p99_us", at(last, "loop.period.p99_us")},
            {"missed_periods", at(last, "loop.missed_periods")},
            {"overruns", at(last, "loop.overruns")},
            {"restarts", rig.starts() - 1}};
  const fs::path exporter = fs::path(o.daemon_path).parent_path() / "pointingctl";
  r.telemetry_event = find_event(exporter, o.out_dir, spec.telemetry_event, t_inject_mono_ns);

  // The verdict.
  auto fail = [&r](const std::string& why) {
    if (r.why.empty()) r.why = why;
  };
  if (spec.expect_exit) {
    if (!exited) fail("the daemon did not exit on SIGTERM");
  } else {
    if (!r.detect_s) fail("the status never showed the fault (" + spec.status_field + ")");
    for (const auto& want : spec.required_states) {
      if (std::find(states_seen.begin(), states_seen.end(), want) == states_seen.end())
        fail("never entered " + want);
    }
    for (const auto& s : states_seen) {
      // A hold is always allowed: on a loaded machine a sample 200 ms late holds the loop for a
      // moment whatever the fault (flights show it before their fault too).
      const bool ok =
          s == "tracking" || s == "acquiring" || s == "hold" ||
          std::find(spec.allowed_states.begin(), spec.allowed_states.end(), s) != spec.allowed_states.end();
      if (!ok) fail("entered " + s + ", not a documented mode for this fault");
    }
    if (!t_recovered)
      fail(fmt::format("not recovered within {:.0f} s of the fault clearing", spec.recover_limit_s));
  }
  if (!spec.telemetry_event.empty() && r.telemetry_event.empty())
    fail("no flight-log event \"" + spec.telemetry_event + "\"");
  r.pass = r.why.empty();
  return r;
}

}  // namespace pointing::bench::faults
