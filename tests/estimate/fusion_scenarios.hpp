#pragma once
// Known-truth scenarios for the attitude estimators: a payload whose base sways as CONTROL.md §4's
// disturbance generator says (tests/models/disturbance), an elevation joint held at a fixed angle, an
// azimuth joint that may spin, and the datasheet sensor models of tests/models/sensors.
//
// Free-pendulum approximation (CONTROL.md §5): the specific force follows the string, i.e. the
// pendulum ("swing") part of the base's pitch and roll is invisible to the accelerometer while the
// gyro sees all of it. The IMU is taken to sit on the azimuth axis (no centripetal term), and the
// base's azimuth motion is taken as removed by the azimuth servo (only the joint profile turns it).
#include <cstdint>
#include <functional>
#include <optional>

#include <Eigen/Geometry>

#include "drivers/common/samples.hpp"
#include "tests/models/disturbance/disturbance.hpp"
#include "tests/models/sensors/imu_model.hpp"
#include "tests/models/sensors/mag_model.hpp"

namespace pointing::estimate_test {

enum class Motion : std::uint8_t { still, turbulent, floating };

struct ScenarioConfig {
  double rate_hz = 200.0;     // the RT loop rate (CONTROL.md §6: ≥ 200 Hz)
  double mag_rate_hz = 75.0;  // HMC5883L fastest continuous rate (Config. Reg. A)
  Motion motion = Motion::still;
  bool tilt_motion = true;  // false: the base sways in pitch (elevation axis) only
  double el_joint_deg = 30.0;
  // Azimuth joint angle as a function of time (rad); default: held at 0.
  std::function<double(double)> az_joint_rad = nullptr;
  // The base also turns with the disturbance's azimuth motion (the turbulent spin, 25.7 °/s RMS) and
  // the azimuth joint takes it out exactly, as a stabilised gimbal does: the IMU keeps its heading
  // while the swing, locked to the payload's axes (CONTROL.md §4, as the bench's world), turns under
  // it. The bench's geometry, at the eval's speed.
  bool base_spin = false;
  // Base tilt offsets (a gondola that hangs crooked), rad.
  double base_pitch_rad = 0.0;
  double base_roll_rad = 0.0;
  double base_heading_rad = 0.0;
  sensors::ImuModelConfig imu{};
  sensors::MagModelConfig mag = sensors::hmc5883l_config();
  // Earth field in NED, µT (an illustrative mid-latitude field: F = 45 µT, dip 50°, declination
  // −1.55° like the paper's site).
  Eigen::Vector3d field_ned_ut = Eigen::Vector3d(28.917 * 0.99963, 28.917 * -0.02705, 34.472);
  double temp_c = 25.0;
};

struct ScenarioStep {
  double t_s = 0.0;
  ImuSample imu;
  std::optional<MagSample> mag;
  double el_joint_rad = 0.0;
  double az_joint_rad = 0.0;
  Eigen::Quaterniond q_elev_to_ned_true = Eigen::Quaterniond::Identity();
  double el_true_rad = 0.0;
  double az_true_rad = 0.0;
  Eigen::Vector3d gyro_bias_true_rps = Eigen::Vector3d::Zero();
};

class Scenario {
 public:
  Scenario(const ScenarioConfig& config, std::uint64_t seed);
  ScenarioStep next();
  double declination_rad() const;
  double inclination_rad() const;  // dip, down positive
  const ScenarioConfig& config() const { return config_; }

 private:
  Eigen::Quaterniond base_attitude(const disturbance::Sample& d) const;
  double spin_rad(const disturbance::Sample& d) const;
  ScenarioConfig config_;
  disturbance::Generator generator_;
  sensors::ImuModel imu_;
  sensors::MagModel mag_;
  std::int64_t step_ = 0;
  std::int64_t mag_count_ = -1;
  Eigen::Quaterniond q_prev_ = Eigen::Quaterniond::Identity();
};

}  // namespace pointing::estimate_test

namespace pointing::estimate_test {

// Elevation error RMS vs truth of the three estimators on one scenario, scored after a warm-up.
struct ElevationComparison {
  double accel_only_deg = 0.0;
  double paper_kalman_deg = 0.0;
  double ours_deg = 0.0;
  double ours_heading_deg = 0.0;     // boresight azimuth error RMS of ours
  double ours_sigma_tilt_deg = 0.0;  // mean reported 1σ (to compare with the error)
  double ours_bias_error_dps = 0.0;  // |estimated − true| gyro bias at the end
  std::uint64_t samples = 0;
};

struct ComparisonSetup {
  ScenarioConfig scenario{};
  double warmup_s = 30.0;
  double scored_s = 60.0;
  // The flight train's pendulum frequency our filter is configured with (MekfConfig::swing_freq_hz;
  // 0 = notch off). CONTROL.md §4's pendulum is 0.2 Hz; a wrong train length is a different value here.
  double ours_swing_freq_hz = 0.2;
  // Our filter's zero-rate model at rest (MekfConfig::rest_detection, EST-29).
  bool ours_rest_detection = true;
};

ElevationComparison compare_elevation(const ComparisonSetup& setup, std::uint64_t seed);

// CONTROL.md §5 setups for pointing-eval fusion and the tests.
ComparisonSetup static_setup();     // still payload at 30°, 0.5 °/s unknown gyro bias
ComparisonSetup sway_setup();       // turbulent sway, 0.2 °/s bias plus a 0.001 °/s² ramp
ComparisonSetup sway_east_setup();  // the same with the boresight east (the field cannot help)
ComparisonSetup sway_spin_setup();  // the same with the base spinning under a stabilised gimbal

}  // namespace pointing::estimate_test
