#pragma once
// The device side of the I/O thread: opens the configured drivers, polls the I2C chips when they
// are due, runs the Dynamixel command/state cycle, writes the PWM servo and receives the GPS —
// all on the io_context, none of it blocking beyond one bounded bus transaction. Samples go to
// the RT loop's inbox; commands come from its outbox. A device missing at start is an error that
// names it (logged and shown in status); its driver keeps re-probing with back-off, so a device
// that appears later is picked up without a restart.
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon/app/pipeline.hpp"
#include "daemon/config/daemon_config.hpp"
#include "drivers/gpio/line.hpp"
#include "drivers/gps/gps_config.hpp"
#include "drivers/i2c/ak8975/ak8975.hpp"
#include "drivers/i2c/hmc5883l/hmc5883l.hpp"
#include "drivers/i2c/mpu9150/mpu9150.hpp"
#include "drivers/servo/dynamixel/bus.hpp"
#include "drivers/servo/dynamixel/mx28.hpp"
#include "drivers/servo/pwm/pwm_servo.hpp"

namespace pointing::drivers::gps {
class GpsSource;
}

namespace pointing::app {

using config::DevicesConfig;


class Devices {
 public:
  Devices(boost::asio::io_context& io, DevicesConfig config, PipelineQueues& queues);
  ~Devices();
  Devices(const Devices&) = delete;
  Devices& operator=(const Devices&) = delete;

  // Opens everything (synchronous: before the io_context runs). Returns one message per device
  // that is missing or failed; the daemon runs on and keeps retrying those.
  std::vector<std::string> start();
  // Last act on shutdown, after the io_context stopped: azimuth velocity 0 and torque off, PWM
  // output disabled, LED off. Returns problems (empty when all actuators are safe).
  std::vector<std::string> safe_stop();
  nlohmann::json status() const;
  // The I2C chips' sample rate actually configured (for the estimator), 0 if no IMU.
  double imu_rate_hz() const;
  bool inhibited() const { return inhibited_; }
  // Called on the I/O thread for every GPS report (besides the push to the RT inbox).
  void set_gps_listener(std::function<void(const GpsFix&)> listener) { gps_listener_ = std::move(listener); }
  // Called on the I/O thread for every IMU sample read (besides the push to the RT inbox).
  void set_imu_listener(std::function<void(const ImuSample&)> listener) { imu_listener_ = std::move(listener); }

 private:
  void arm_tick();
  void on_tick();
  void poll_i2c(std::int64_t now_ns);
  void cycle_azimuth(std::int64_t now_ns);
  void drive_elevation();
  void open_i2c_bus(std::int64_t now_ns);
  void note_error(const std::string& device, const std::string& message);

  boost::asio::io_context& io_;
  DevicesConfig config_;
  PipelineQueues& q_;
  boost::asio::steady_timer tick_timer_;
  std::chrono::steady_clock::time_point next_tick_{};

  std::unique_ptr<drivers::i2c::I2cBus> i2c_bus_;
  std::int64_t i2c_retry_at_ns_ = 0;
  std::int64_t i2c_retry_delay_ns_ = 100'000'000;
  std::string i2c_error_;
  std::unique_ptr<drivers::i2c::Mpu9150> mpu_;
  std::unique_ptr<drivers::i2c::Ak8975> ak_;
  std::unique_ptr<drivers::i2c::Hmc5883l> hmc_;

  std::unique_ptr<drivers::gpio::OutputLine> direction_line_;
  std::unique_ptr<drivers::dynamixel::Bus> dxl_bus_;
  std::unique_ptr<drivers::dynamixel::Mx28> mx28_;
  bool mx28_started_ = false;
  bool calm_gains_configured() const {
    return config_.calm_position_p_gain >= 0 && config_.dynamixel_bus.protocol == drivers::dynamixel::Protocol::v2;
  }
  bool calm_gains_applied_ = false;
  std::uint64_t az_gain_switches_ = 0;
  std::int64_t mx28_retry_at_ns_ = 0;
  std::int64_t mx28_retry_delay_ns_ = 200'000'000;
  AzServoCommand last_az_command_{};
  bool have_az_command_ = false;
  std::int64_t next_az_cycle_ns_ = 0;
  std::uint64_t az_stale_command_stops_ = 0;
  std::uint64_t az_cycle_failures_ = 0;
  bool rate_goal_active_ = false;  // velocity commands served by a position-mode servo
  double rate_goal_rad_ = 0.0;

  std::optional<drivers::pwm::PwmServo> pwm_;
  std::uint64_t pwm_errors_ = 0;

  std::unique_ptr<drivers::gps::GpsSource> gps_;
  std::function<void(const GpsFix&)> gps_listener_;
  std::function<void(const ImuSample&)> imu_listener_;
  std::unique_ptr<drivers::gpio::OutputLine> led_line_;
  std::unique_ptr<drivers::gpio::InputLine> inhibit_line_;
  bool inhibited_ = false;
  std::uint64_t ticks_ = 0;

  std::vector<std::pair<std::string, std::string>> errors_;  // device → last start/run error
};

}  // namespace pointing::app
