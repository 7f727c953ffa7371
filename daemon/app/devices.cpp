#include "daemon/app/devices.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "daemon/common/mono_clock.hpp"
#include "drivers/gpio/gpiod_line.hpp"
#include "drivers/gps/gps_source.hpp"
#include "drivers/i2c/linux_i2c_dev.hpp"
#include "drivers/i2c/socket_i2c.hpp"

namespace pointing::app {

namespace i2c = drivers::i2c;
namespace dxl = drivers::dynamixel;

namespace {
constexpr std::int64_t kMaxRetryDelayNs = 5'000'000'000;

nlohmann::json driver_counters(const i2c::DriverCounters& c) {
  return {{"samples", c.samples},       {"nack", c.nack},
          {"timeout", c.timeout},       {"bus_error", c.bus_error},
          {"bad_register", c.bad_register}, {"data_not_ready", c.data_not_ready},
          {"overflow", c.overflow},     {"data_error", c.data_error},
          {"reconfigures", c.reconfigures}, {"lost", c.lost}};
}
}  // namespace

Devices::Devices(boost::asio::io_context& io, DevicesConfig config, PipelineQueues& queues)
    : io_(io), config_(std::move(config)), q_(queues), tick_timer_(io) {}

Devices::~Devices() = default;

void Devices::note_error(const std::string& device, const std::string& message) {
  // A fault event for the flight log (through the RT inbox: the logger has one producer).
  IoEvent ev;
  ev.t_mono_ns = mono_now_ns();
  ev.code = 2;  // telemetry::EventCode::fault
  const std::size_t n = std::min(message.size(), sizeof(ev.text) - 1);
  std::memcpy(ev.text, message.data(), n);
  q_.events.push(ev);
  for (auto& [d, m] : errors_) {
    if (d == device) {
      if (m != message) spdlog::error("{}", message);
      m = message;
      return;
    }
  }
  spdlog::error("{}", message);
  errors_.emplace_back(device, message);
}

void Devices::open_i2c_bus(std::int64_t now_ns) {
  if (i2c_bus_) return;
  if (now_ns < i2c_retry_at_ns_) return;
  if (!(config_.imu_enabled || config_.ak8975_enabled || config_.hmc5883l_enabled)) return;
  if (config_.i2c_transport == "socket") {
    auto bus = i2c::SocketI2c::connect(config_.i2c_path);
    if (bus) i2c_bus_ = std::move(*bus);
    else i2c_error_ = bus.error().message;
  } else {
    auto bus = i2c::LinuxI2cDev::open(config_.i2c_path);
    if (bus) i2c_bus_ = std::move(*bus);
    else i2c_error_ = bus.error().message;
  }
  if (!i2c_bus_) {
    note_error("i2c", fmt::format("I2C bus {} unavailable: {} (retrying)", config_.i2c_path, i2c_error_));
    i2c_retry_at_ns_ = now_ns + i2c_retry_delay_ns_;
    i2c_retry_delay_ns_ = std::min(kMaxRetryDelayNs, i2c_retry_delay_ns_ * 2);
    return;
  }
  i2c_error_.clear();
  if (config_.imu_enabled) {
    mpu_ = std::make_unique<i2c::Mpu9150>(*i2c_bus_, config_.mpu9150);
    if (auto r = mpu_->start(); !r) note_error("imu", r.error());
  }
  if (config_.ak8975_enabled) {
    ak_ = std::make_unique<i2c::Ak8975>(*i2c_bus_, config_.ak8975);
    if (auto r = ak_->start(); !r) note_error("ak8975", r.error());
  }
  if (config_.hmc5883l_enabled) {
    hmc_ = std::make_unique<i2c::Hmc5883l>(*i2c_bus_, config_.hmc5883l);
    if (auto r = hmc_->start(); !r) note_error("magnetometer", r.error());
  }
}

std::vector<std::string> Devices::start() {
  const std::int64_t now = mono_now_ns();
  open_i2c_bus(now);

  if (config_.azimuth_enabled) {
    if (config_.dynamixel_direction_line) {
      auto line = drivers::gpio::open_gpiod_output(*config_.dynamixel_direction_line);
      if (line) direction_line_ = std::move(*line);
      else note_error("dynamixel_direction", line.error());
    }
    dxl_bus_ = std::make_unique<dxl::Bus>(io_, config_.dynamixel_bus, direction_line_.get());
    mx28_ = std::make_unique<dxl::Mx28>(*dxl_bus_, config_.mx28);
    if (auto r = dxl_bus_->open(); !r) {
      note_error("azimuth", r.error());
    } else if (auto s = mx28_->start(); !s) {
      note_error("azimuth", s.error());
    } else {
      mx28_started_ = true;
    }
    mx28_retry_at_ns_ = now + mx28_retry_delay_ns_;
  }

  if (config_.elevation_enabled) {
    auto pwm = drivers::pwm::PwmServo::open(config_.pwm_servo);
    if (pwm) pwm_.emplace(std::move(*pwm));
    else note_error("elevation", pwm.error());
  }

  if (config_.gps_enabled) {
    gps_ = drivers::gps::make_gps_source(io_, config_.gps, [this](const GpsFix& fix) {
      q_.gps.push(fix);
      if (gps_listener_) gps_listener_(fix);
    });
    gps_->start();
  }

  if (config_.status_led_line) {
    auto line = drivers::gpio::open_gpiod_output(*config_.status_led_line);
    if (line) led_line_ = std::move(*line);
    else note_error("status_led", line.error());
  }
  if (config_.inhibit_input_line) {
    auto line = drivers::gpio::open_gpiod_input(*config_.inhibit_input_line);
    if (line) inhibit_line_ = std::move(*line);
    else note_error("inhibit_input", line.error());
  }

  next_tick_ = std::chrono::steady_clock::now();
  arm_tick();
  std::vector<std::string> out;
  for (const auto& [d, m] : errors_) out.push_back(m);
  return out;
}

void Devices::arm_tick() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / config_.io_tick_hz));
  next_tick_ += period;
  const auto now = std::chrono::steady_clock::now();
  if (next_tick_ < now) next_tick_ = now + period;  // fell behind: no burst of catch-up ticks
  tick_timer_.expires_at(next_tick_);
  tick_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    on_tick();
    arm_tick();
  });
}

void Devices::on_tick() {
  const std::int64_t now = mono_now_ns();
  ++ticks_;
  if (!i2c_bus_) open_i2c_bus(now);
  poll_i2c(now);
  if (inhibit_line_ && ticks_ % 50 == 0) {
    auto v = inhibit_line_->read_active();
    if (v) {
      if (*v != inhibited_) spdlog::warn("inhibit input {}: actuators {}", *v ? "asserted" : "released", *v ? "held" : "free");
      inhibited_ = *v;
    }
  }
  cycle_azimuth(now);
  drive_elevation();
  if (led_line_ && ticks_ % 250 == 0) {
    // Heartbeat blink at 2 Hz while the I/O thread runs; solid when a device is in error.
    (void)led_line_->set_active(errors_.empty() ? !led_line_->last_set_active() : true);
  }
}

void Devices::poll_i2c(std::int64_t now_ns) {
  if (mpu_ && now_ns >= mpu_->next_poll_ns()) {
    // Drain every sample that is due (the chip may have produced more than one per tick).
    for (int i = 0; i < 4; ++i) {
      auto s = mpu_->poll();
      if (!s) break;
      q_.imu.push(*s);
      if (imu_listener_) imu_listener_(*s);
      if (mono_now_ns() < mpu_->next_poll_ns()) break;
    }
  }
  if (ak_ && now_ns >= ak_->next_poll_ns()) {
    if (auto s = ak_->poll()) q_.mag.push(*s);
  }
  if (hmc_ && now_ns >= hmc_->next_poll_ns()) {
    if (auto s = hmc_->poll()) q_.mag.push(*s);
  }
}

void Devices::cycle_azimuth(std::int64_t now_ns) {
  AzServoCommand cmd;
  while (q_.az_commands.pop(cmd)) {
    last_az_command_ = cmd;
    have_az_command_ = true;
  }
  if (!mx28_) return;
  if (!mx28_started_) {
    // The servo was missing or failed at start: retry its start-up with back-off (synchronous
    // but bounded by the bus timeouts; the io_context is not running a transaction now).
    if (now_ns < mx28_retry_at_ns_ || dxl_bus_->busy()) return;
    Result<void, std::string> s{};
    if (!dxl_bus_->is_open()) s = dxl_bus_->open();
    if (s) s = mx28_->start();
    if (s) {
      mx28_started_ = true;
      spdlog::info("azimuth servo started on {}", config_.dynamixel_bus.port);
    } else {
      note_error("azimuth", s.error());
      mx28_retry_delay_ns_ = std::min(kMaxRetryDelayNs, mx28_retry_delay_ns_ * 2);
      mx28_retry_at_ns_ = now_ns + mx28_retry_delay_ns_;
    }
    return;
  }
  if (dxl_bus_->busy() || now_ns < next_az_cycle_ns_) return;
  next_az_cycle_ns_ = now_ns + static_cast<std::int64_t>(1e9 / config_.servo_cycle_hz);
  AzServoCommand out = last_az_command_;
  const bool stale = !have_az_command_ ||
                     now_ns - last_az_command_.t_mono_ns > static_cast<std::int64_t>(config_.command_timeout_s * 1e9);
  if (stale || inhibited_) {
    // No fresh command (RT loop stalled or not yet commanding) or inhibited: hold still.
    if (have_az_command_ && stale) ++az_stale_command_stops_;
    out = AzServoCommand{now_ns, AzCommandMode::velocity, 0.0, 0.0};
  }
  if (calm_gains_configured() && out.calm_gains != calm_gains_applied_) {
    // Gain schedule: this servo cycle writes the gains instead (one 5 ms cycle without a goal; the
    // servo holds its last one). On failure the next cycle tries again.
    const bool want_calm = out.calm_gains;
    const auto& m = config_.mx28;
    const auto startup = [](int configured, int factory) { return configured >= 0 ? configured : factory; };
    namespace p2 = dxl::mx28::p2;
    const int d = want_calm ? config_.calm_position_d_gain : startup(m.position_d_gain, p2::kFactoryPositionDGain);
    const int i = want_calm ? config_.calm_position_i_gain : startup(m.position_i_gain, p2::kFactoryPositionIGain);
    const int p = want_calm ? config_.calm_position_p_gain : startup(m.position_p_gain, p2::kFactoryPositionPGain);
    mx28_->async_set_position_gains(d, i, p, [this, want_calm](const Result<void, dxl::Mx28Error>& r) {
      if (r) {
        calm_gains_applied_ = want_calm;
        ++az_gain_switches_;
        spdlog::info("azimuth servo: {} position gains", want_calm ? "calm" : "start-up");
      } else {
        ++az_cycle_failures_;
      }
    });
    return;
  }
  if (out.mode == AzCommandMode::velocity && config_.mx28.mode != dxl::Mx28Mode::velocity) {
    // The servo runs its position loop (extended position mode): a rate command (calibration spin,
    // hold-still) becomes a goal advancing at that rate from where the joint is.
    const double dt_s = 1.0 / config_.servo_cycle_hz;
    if (!rate_goal_active_) {
      rate_goal_rad_ = mx28_->last_state().joint_rad;
      rate_goal_active_ = true;
    }
    rate_goal_rad_ += out.joint_rate_rps * dt_s;
    out.mode = AzCommandMode::position;
    out.joint_rad = rate_goal_rad_;
  } else {
    rate_goal_active_ = false;
  }
  mx28_->async_cycle(out, [this](const Result<AzServoState, dxl::Mx28Error>& r) {
    if (r) {
      q_.az_state.push(*r);
    } else {
      ++az_cycle_failures_;
    }
  });
}

void Devices::drive_elevation() {
  ElServoCommand cmd;
  bool have = false;
  while (q_.el_commands.pop(cmd)) have = true;
  if (!have || !pwm_) return;
  if (inhibited_) return;
  if (auto r = pwm_->command(cmd); !r) ++pwm_errors_;
}

std::vector<std::string> Devices::safe_stop() {
  std::vector<std::string> problems;
  tick_timer_.cancel();
  if (gps_) gps_->stop();
  if (mx28_ && mx28_started_) {
    if (auto r = mx28_->safe_stop(); !r) problems.push_back(r.error());
  }
  if (pwm_) {
    if (auto r = pwm_->disable(); !r) {
      problems.push_back(fmt::format("elevation PWM disable failed: {}", drivers::pwm::to_string(r.error())));
    }
  }
  if (led_line_) (void)led_line_->set_active(false);
  return problems;
}

double Devices::imu_rate_hz() const { return mpu_ ? mpu_->settings().sample_rate_hz : 0.0; }

nlohmann::json Devices::status() const {
  using nlohmann::json;
  json j;
  auto error_of = [this](const std::string& device) -> json {
    for (const auto& [d, m] : errors_) if (d == device) return m;
    return nullptr;
  };
  j["i2c"] = {{"transport", config_.i2c_transport}, {"path", config_.i2c_path}, {"open", i2c_bus_ != nullptr},
              {"error", i2c_error_.empty() ? json() : json(i2c_error_)}};
  if (mpu_) {
    j["imu"] = {{"device", mpu_->describe()}, {"state", i2c::to_string(mpu_->state())},
                {"rate_hz", mpu_->settings().sample_rate_hz}, {"counters", driver_counters(mpu_->counters())},
                {"error", error_of("imu")}};
  } else {
    j["imu"] = config_.imu_enabled ? json{{"state", "no bus"}, {"error", error_of("imu")}} : json();
  }
  if (hmc_) {
    j["magnetometer"] = {{"device", hmc_->describe()}, {"state", i2c::to_string(hmc_->state())},
                         {"self_test_passed", hmc_->self_test().passed},
                         {"counters", driver_counters(hmc_->counters())}, {"error", error_of("magnetometer")}};
  } else {
    j["magnetometer"] = config_.hmc5883l_enabled ? json{{"state", "no bus"}} : json();
  }
  if (ak_) {
    j["ak8975"] = {{"state", i2c::to_string(ak_->state())}, {"counters", driver_counters(ak_->counters())}};
  }
  if (mx28_) {
    const auto& c = mx28_->counters();
    const auto& bc = dxl_bus_->counters();
    const auto& lat = dxl_bus_->latency();
    const auto& st = mx28_->last_state();
    j["azimuth"] = {{"port", config_.dynamixel_bus.port},
                    {"started", mx28_started_},
                    {"model", mx28_->model_number()},
                    {"torque_on", mx28_->torque_on()},
                    {"joint_deg", st.joint_rad * 180.0 / 3.14159265358979323846},
                    {"temp_c", st.temp_c},
                    {"voltage_v", st.voltage_v},
                    {"error_bits", st.error_bits},
                    {"cycles", c.cycles},
                    {"bus_failures", c.bus_failures},
                    {"rejected", c.rejected},
                    {"reconfigurations", c.reconfigurations},
                    {"status_with_error", c.status_with_error},
                    {"stale_command_stops", az_stale_command_stops_},
                    {"calm_gains", calm_gains_applied_},
                    {"gain_switches", az_gain_switches_},
                    {"cycle_failures", az_cycle_failures_},
                    {"transactions", bc.transactions},
                    {"attempt_timeouts", bc.attempt_timeouts},
                    {"round_trip_last_us", static_cast<double>(lat.last_ns()) / 1e3},
                    {"round_trip_p99_us", static_cast<double>(lat.percentile_ns(0.99)) / 1e3},
                    {"round_trip_max_us", static_cast<double>(lat.max_ns()) / 1e3},
                    {"error", error_of("azimuth")}};
  } else {
    j["azimuth"] = config_.azimuth_enabled ? json{{"started", false}, {"error", error_of("azimuth")}} : json();
  }
  if (pwm_) {
    const auto& c = pwm_->counters();
    j["elevation"] = {{"enabled", pwm_->enabled()},     {"pulse_us", static_cast<double>(pwm_->pulse_ns()) / 1e3},
                      {"joint_deg", pwm_->last_joint_deg()}, {"commands", c.commands},
                      {"angle_clamped", c.angle_clamped}, {"pulse_clamped", c.pulse_clamped},
                      {"write_errors", c.write_errors}};
  } else {
    j["elevation"] = config_.elevation_enabled ? json{{"enabled", false}, {"error", error_of("elevation")}} : json();
  }
  if (gps_) {
    auto s = gps_->status();
    static constexpr const char* kLink[] = {"stopped", "connecting", "connected", "backing_off"};
    j["gps_link"] = {{"source", config_.gps.kind == GpsSourceKind::gpsd ? "gpsd" : "serial"},
                     {"state", kLink[static_cast<int>(s.state)]},
                     {"connects", s.connects},
                     {"open_failures", s.open_failures},
                     {"disconnects", s.disconnects},
                     {"silence_timeouts", s.silence_timeouts},
                     {"bytes", s.bytes},
                     {"fixes", s.fixes}};
  }
  j["inhibited"] = inhibited_;
  return j;
}

}  // namespace pointing::app
