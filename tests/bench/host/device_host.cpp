#include "tests/bench/host/device_host.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "daemon/common/mono_clock.hpp"
#include "tests/fakes/starcam/starcam_lines.hpp"
#include "tests/models/sensors/mag_model.hpp"

namespace pointing::bench {
namespace {

namespace fs = std::filesystem;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Dynamixel units (e-Manual, docs/HARDWARE.md §6.3): 2.0 velocity 0.229 rpm, 1.0 speed 0.114 rpm;
// 4096 pulses/rev.
constexpr double kP2VelocityRpm = 0.229;
constexpr double kP1SpeedRpm = 0.114;
constexpr double kPulsesPerRev = 4096.0;
// 1.0 wheel-mode Moving Speed / Present Speed: bit 10 set = CW (negative; CCW positive).
constexpr std::uint32_t kP1DirectionBit = 0x400;
// Present Voltage ×10 at the 12 V supply (MX-28 datasheet recommended voltage); the 40 °C case
// temperature is assumed.
constexpr std::uint16_t kSupplyX10 = 120;
constexpr std::uint8_t kServoTempC = 40;
// The PWM servo reads one frame every 3 ms (333 Hz, docs/HARDWARE.md §7.2); poll the sysfs files that often.
constexpr int kPwmPollEveryTicks = 3;

void replace_symlink(const fs::path& link, const fs::path& target) {
  std::error_code ec;
  fs::remove(link, ec);
  fs::create_directories(link.parent_path());
  fs::create_symlink(target, link);
}

Vec3d to_array(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

DeviceHost::DeviceHost(const DeviceHostOptions& options) : options_(options) {
  fs::create_directories(options_.out_dir / "dev");
  auto clock = [] { return mono_now_ns(); };
  mpu_ = std::make_unique<fakes::i2c::FakeMpu9150>(clock, 0x68);
  hmc_ = std::make_unique<fakes::i2c::FakeHmc5883l>(clock, 0x1E);
  bus_ = std::make_unique<fakes::i2c::FakeI2cBus>("bench-i2c");
  bus_->attach(*mpu_);  // the AK8975 answers through the MPU's bypass
  bus_->attach(*hmc_);

  imu_noise_ = std::make_unique<ImuNoise>(
      bench_imu_config(disturbance::mix_seed(options_.seed, 20), options_.world.imu),
      disturbance::mix_seed(options_.seed, 21));
  hmc_noise_ = std::make_unique<MagNoise>(sensors::hmc5883l_config().noise_ut,
                                          disturbance::mix_seed(options_.seed, 22));
  mpu_->set_noise_hook([this](std::int64_t t, Vec3d& a, Vec3d& g, double& temp_c) {
    imu_noise_->apply(t, a, g, temp_c);
    if (input_faults_.zero_vectors) {
      a = {};
      g = {};
    } else if (input_faults_.imu_stuck && have_stuck_sample_) {
      a = stuck_accel_mps2_;
      g = stuck_gyro_rps_;
      temp_c = stuck_temp_c_;
    } else {
      stuck_accel_mps2_ = a;
      stuck_gyro_rps_ = g;
      stuck_temp_c_ = temp_c;
      have_stuck_sample_ = true;
    }
  });
  hmc_->set_noise_hook([this](std::int64_t, Vec3d& f) {
    hmc_noise_->apply(f);
    if (input_faults_.zero_vectors) f = {};
  });
  // AK8975: quantisation (0.3 µT LSB) is its noise (docs/CONTROL.md §5); the fake quantises.

  const fs::path sock = options_.out_dir / "dev" / "i2c.sock";
  if (sock.string().size() > 100)
    throw std::runtime_error("output path too long for a Unix socket: " + sock.string());
  i2c_server_ = std::make_unique<fakes::i2c::I2cSocketServer>(sock.string(), *bus_);
  i2c_server_->start();

  testing::FakeMx28::Options mo;
  mo.protocol = options_.dxl_protocol;
  mo.id = options_.dxl_id;
  mx28_ = std::make_unique<testing::FakeMx28>(mo);
  replace_symlink(options_.out_dir / "dev" / "ttyDXL", mx28_->port_path());

  fakes::gps::FakeGpsPtyConfig gc;
  gc.symlink_path = (options_.out_dir / "dev" / "ttyGPS").string();
  gps_ = std::make_unique<fakes::gps::FakeGpsPty>(gc);

  if (options_.world.star_camera.enabled) {
    star_pty_ =
        std::make_unique<fakes::starcam::FakeStarcamPty>((options_.out_dir / "dev" / "ttySTAR").string());
    star_camera_ = std::make_unique<StarCameraModel>(options_.world.star_camera, options_.seed);
  }

  pwm_ = std::make_unique<testing::FakeSysfsPwm>(0, 2, 0);
  replace_symlink(options_.out_dir / "sys" / "class" / "pwm", pwm_->root());
}

DeviceHost::~DeviceHost() {
  if (i2c_server_) i2c_server_->stop();
}

void DeviceHost::actuate_mx28(models::Mx28Model& servo) {
  const testing::FakeMx28::Commanded c = mx28_->commanded();
  using Mode = testing::FakeMx28::Mode;
  models::Mx28Mode mode = models::Mx28Mode::torque_off;
  if (c.torque_on) {
    switch (c.mode) {
      case Mode::wheel:
      case Mode::velocity:
        mode = models::Mx28Mode::velocity;
        break;
      case Mode::pwm:
        mode = models::Mx28Mode::pwm;
        break;
      default:
        mode = models::Mx28Mode::position;
        break;
    }
  }
  if (!mode_applied_ || mode != applied_mode_) {
    servo.set_mode(mode);
    applied_mode_ = mode;
    mode_applied_ = true;
  }
  if (options_.dxl_protocol == 2) {
    // The position loop runs on whatever gains the daemon wrote (factory 0/0/850 otherwise).
    const auto d = static_cast<int>(mx28_->table_value(80, 2));
    const auto i = static_cast<int>(mx28_->table_value(82, 2));
    const auto p = static_cast<int>(mx28_->table_value(84, 2));
    const models::Mx28Params& now = servo.params();
    if (d != now.position_d_gain || i != now.position_i_gain || p != now.position_p_gain) {
      servo.set_position_gains(d, i, p);
    }
  }
  const double gear = servo.params().external_gear;  // horn turns `gear` times per gimbal turn
  if (mode == models::Mx28Mode::velocity) {
    double horn_rpm = 0.0;
    if (options_.dxl_protocol == 2) {
      horn_rpm = c.goal_velocity * kP2VelocityRpm;
    } else {
      horn_rpm = static_cast<double>(c.moving_speed & 0x3FFu) * kP1SpeedRpm;
      if (c.moving_speed & kP1DirectionBit) horn_rpm = -horn_rpm;
    }
    servo.set_goal_velocity(horn_rpm * kTwoPi / 60.0 / gear);
  } else if (mode == models::Mx28Mode::position) {
    servo.set_goal_position(c.goal_position * kTwoPi / kPulsesPerRev / gear);
  } else if (mode == models::Mx28Mode::pwm) {
    const auto raw = static_cast<std::int16_t>(mx28_->table_value(100, 2));  // Goal PWM (2.0 address 100)
    servo.set_goal_pwm(static_cast<double>(raw) / servo.params().pwm_limit);
  }
}

void DeviceHost::actuate_pwm(models::PwmServoModel& servo) {
  if (++pwm_poll_divider_ < kPwmPollEveryTicks) return;
  pwm_poll_divider_ = 0;
  const testing::FakeSysfsPwm::Channel ch = pwm_->read(options_.pwm_channel);
  const bool on = ch.exported && ch.enabled && ch.valid() && ch.duty_ns > 0;
  if (!on) {
    servo.set_command(servo.joint_deg(), false);  // no pulses: a hobby servo goes limp
    return;
  }
  ++pwm_valid_;
  const double pulse_us = static_cast<double>(ch.duty_ns) * 1e-3;
  const double joint_deg = (pulse_us - options_.pulse_at_0deg_us) /
                           (options_.pulse_at_90deg_us - options_.pulse_at_0deg_us) * 90.0;
  servo.set_command(joint_deg, true);
}

void DeviceHost::actuate(World& world) {
  actuate_mx28(world.azimuth_servo());
  actuate_pwm(world.elevation_servo());
}

void DeviceHost::feed(const World& world) {
  const SensorInputs& in = world.inputs();
  mpu_->set_specific_force_mps2(to_array(in.specific_force_elev_mps2));
  mpu_->set_rate_rps(to_array(in.rate_elev_rps));
  mpu_->set_temp_c(in.temp_c);
  mpu_->ak8975().set_field_ut(input_faults_.zero_vectors ? Vec3d{} : to_array(in.field_ak_ut));
  // Saturated: 1000 µT on every axis, far beyond the ±130 µT of the 1.3 Ga range (a magnet nearby).
  hmc_->set_field_ut(input_faults_.mag_saturated ? Vec3d{1000.0, 1000.0, 1000.0} : to_array(in.field_hmc_ut));

  const models::Mx28Model& az = world.azimuth_servo_const();
  const std::int64_t pos = az.present_position_pulses();
  const std::int64_t vel = az.present_velocity_units();  // 0.229 rpm units (2.0)
  if (options_.dxl_protocol == 2) {
    mx28_->set_present(static_cast<std::int32_t>(pos), static_cast<std::int32_t>(vel), 0, kSupplyX10,
                       kServoTempC);
  } else {
    const double rpm = static_cast<double>(vel) * kP2VelocityRpm;
    auto speed = static_cast<std::int32_t>(std::lround(std::abs(rpm) / kP1SpeedRpm)) & 0x3FF;
    if (rpm < 0.0) speed |= static_cast<std::int32_t>(kP1DirectionBit);
    const auto wrapped = static_cast<std::int32_t>(((pos % 4096) + 4096) % 4096);
    mx28_->set_present(wrapped, speed, 0, kSupplyX10, kServoTempC);
  }

  // NMEA at 1 Hz of simulated UTC (docs/HARDWARE.md §8.1): the fix of each whole second, sent once the
  // receiver's latency has passed.
  const std::int64_t second = in.gps.utc_unix_ns / 1'000'000'000LL;
  if (second != last_gps_second_) {
    last_gps_second_ = second;
    pending_fix_ = in.gps;
    pending_fix_.utc_unix_ns = second * 1'000'000'000LL;
    pending_fix_due_ns_ = pending_fix_.utc_unix_ns +
                          static_cast<std::int64_t>(std::llround(options_.world.gps.latency_s * 1e9));
  }
  if (pending_fix_due_ns_ >= 0 && in.gps.utc_unix_ns >= pending_fix_due_ns_) {
    pending_fix_due_ns_ = -1;
    emit_gps(pending_fix_);
  }
  feed_star_camera(world);
}

void DeviceHost::feed_star_camera(const World& world) {
  if (!star_camera_) return;
  const Truth& tr = world.truth();
  if (star_camera_->exposure_due(tr.utc_ns)) {
    star_pending_.push_back(star_camera_->expose(tr.utc_ns, tr.r_elev_to_ned, world.inputs().rate_elev_rps,
                                                 tr.lat_deg, tr.lon_deg, tr.height_m));
  }
  while (!star_pending_.empty() && tr.utc_ns >= star_pending_.front().due_utc_ns) {
    const StarCameraReport& r = star_pending_.front();
    const double t_s = static_cast<double>(r.exposure_utc_ns) * 1e-9;
    const std::string line = r.solved
                                 ? fakes::starcam::solution_line(t_s, r.ra_deg, r.dec_deg, r.roll_deg,
                                                                 r.sigma_cross_arcsec, r.sigma_roll_arcsec)
                                 : fakes::starcam::no_solution_line(t_s, r.reason);
    if (star_pty_->write(line)) ++star_lines_;
    star_pending_.pop_front();
  }
}

void DeviceHost::emit_gps(fakes::gps::FakeGpsState fix) {
  const InputFaults& f = input_faults_;
  if (f.gps_no_fix) fix.fix = false;
  // 1 km north is 1000 m over the meridian's radius; the spherical Earth is plenty for a jump.
  constexpr double kEarthRadiusM = 6'371'000.0;
  fix.lat_deg += f.gps_north_offset_m / kEarthRadiusM * 180.0 / std::numbers::pi;
  fix.utc_unix_ns += f.gps_utc_offset_ns;
  const std::string burst = gps_->emitter().burst(fix);
  std::string bytes;
  switch (f.gps_stream) {
    case GpsStream::normal:
      bytes = burst;
      break;
    case GpsStream::garbage:  // line noise before the burst: bytes outside any sentence
      for (int i = 0; i < 64; ++i) bytes += static_cast<char>(0x80 + (i * 37) % 0x7F);
      bytes += "\x01\x02 noise \x7f" + burst;
      break;
    case GpsStream::partial:  // each sentence cut short and the next one started at once
      for (std::size_t start = 0; start < burst.size();) {
        const std::size_t end = burst.find("\r\n", start);
        const std::size_t len = (end == std::string::npos ? burst.size() : end) - start;
        bytes += burst.substr(start, len / 2);
        start = end == std::string::npos ? burst.size() : end + 2;
      }
      bytes += "\r\n";
      break;
    case GpsStream::over_long:  // a 300-character sentence before the burst
      bytes = "$GPTXT," + std::string(300, 'A') + "*00\r\n" + burst;
      break;
    case GpsStream::wrong_baud:
      // 4800-baud bytes read at 9600: each start bit and data bit seen twice, so every byte reads
      // as two bytes of doubled bits; never a '$'. A fixed mapping stands in for the line's pattern.
      for (const char c : burst) {
        const auto u = static_cast<unsigned char>(c);
        bytes += static_cast<char>(0x80 | (u & 0x0F) << 3);
        bytes += static_cast<char>(0xF0 | (u >> 4));
      }
      break;
  }
  if (gps_->write_raw(bytes)) ++gps_bursts_;
}

void DeviceHost::unplug_mx28() {
  mx28_->unplug();
  std::error_code ec;
  fs::remove(options_.out_dir / "dev" / "ttyDXL", ec);
}

void DeviceHost::plug_in_mx28() {
  mx28_->plug_in();
  replace_symlink(options_.out_dir / "dev" / "ttyDXL", mx28_->port_path());
}

std::vector<std::string> DeviceHost::fault_names() {
  return {"imu_silent", "imu_back", "imu_brownout",    "hmc_silent", "hmc_back",
          "dxl_silent", "dxl_back", "dxl_power_cycle", "gps_hangup", "gps_back"};
}

bool DeviceHost::inject_fault(const std::string& name) {
  if (name == "imu_silent")
    mpu_->set_unresponsive(true);
  else if (name == "imu_back")
    mpu_->set_unresponsive(false);
  else if (name == "imu_brownout")
    mpu_->brown_out();
  else if (name == "hmc_silent")
    hmc_->set_unresponsive(true);
  else if (name == "hmc_back")
    hmc_->set_unresponsive(false);
  else if (name == "dxl_silent")
    mx28_->set_silent(true);
  else if (name == "dxl_back")
    mx28_->set_silent(false);
  else if (name == "dxl_power_cycle")
    mx28_->power_cycle();
  else if (name == "gps_hangup")
    gps_->hang_up();
  else if (name == "gps_back")
    gps_->reopen();
  else
    return false;
  return true;
}

DeviceCounters DeviceHost::counters() const {
  DeviceCounters c;
  c.imu_samples = mpu_->samples_latched();
  c.i2c_frames = i2c_server_->stats().frames_ok;
  c.dxl_packets = mx28_->counters().packets;
  c.gps_bursts = gps_bursts_;
  c.pwm_frames_valid = pwm_valid_;
  c.star_lines = star_lines_;
  if (star_camera_) c.star_camera = star_camera_->counts();
  return c;
}

}  // namespace pointing::bench
