#pragma once
// What the RT pipeline publishes for status each tick (via Seqlock). Trivially copyable; a value
// that is not produced is NaN (or an invalid flag) and appears as null in the status JSON —
// never invented.
#include <cstdint>
#include <limits>

namespace pointing::app {

constexpr double kNotProduced = std::numeric_limits<double>::quiet_NaN();

struct PipelineSnapshot {
  std::int64_t t_mono_ns = 0;
  std::int64_t start_mono_ns = 0;
  std::int64_t utc_ns = 0;
  std::uint64_t tick = 0;
  char state[16] = "init";
  std::uint64_t operator_commands = 0;
  std::uint64_t imu_samples = 0;
  std::uint64_t mag_samples = 0;
  std::uint64_t gps_fixes = 0;
  std::uint64_t servo_states = 0;
  // Attitude of the boresight (elevation frame), degrees.
  double boresight_az_deg = kNotProduced;
  double boresight_el_deg = kNotProduced;
  double base_tilt_deg = kNotProduced;
  double sigma_heading_deg = kNotProduced;
  double sigma_tilt_deg = kNotProduced;
  // The estimator's field model (estimate::AttitudeEstimate): the WMM's declination and inclination
  // for ours, the configured constant declination and no inclination for the paper's.
  double declination_deg = kNotProduced;
  double inclination_deg = kNotProduced;
  // GPS velocity aiding (daemon/estimate/README.md): in use, and the estimator's horizontal velocity.
  bool velocity_aided = false;
  double velocity_north_mps = kNotProduced;
  double velocity_east_mps = kNotProduced;
  double gps_extra_latency_s = 0.0;  // the receiver's lag beyond its configured one, as learned
  // The IMU stands still and the zero-rate model holds the attitude
  // (daemon/estimate/README.md).
  bool at_rest = false;
  // Star camera solutions the estimator took, refused (gate), reopened its attitude for, or could not
  // place (exposure older than its history); the last one's |residual|.
  std::uint32_t star_applied = 0;
  std::uint32_t star_gated = 0;
  std::uint32_t star_reopened = 0;
  std::uint32_t star_too_old = 0;
  double star_last_residual_arcsec = kNotProduced;
  double gyro_bias_dps = kNotProduced;
  bool heading_valid = false;
  double heading_sync_offset_deg = 0.0;  // the sky alignment's azimuth offset
  // The estimator's own attitude of the elevation frame, before the sky alignment: what a sync
  // records (daemon/app/alignment_service.hpp).
  bool raw_attitude_valid = false;
  double q_raw_elev_to_ned_wxyz[4] = {1.0, 0.0, 0.0, 0.0};
  // Samples the estimator refused since start: accelerometer off 1 g (sway, shock), magnetometer
  // overflow, |B| gate (a calibration with a field strength), too little horizontal field, innovation gate.
  std::uint32_t accel_rejected = 0;
  std::uint32_t mag_rejected = 0;
  bool gyro_bias_captured = false;
  bool bias_capture_active = false;
  // Target and error.
  char target_name[32] = "";
  double target_az_deg = kNotProduced;
  double target_el_deg = kNotProduced;
  double target_az_rate_dps = kNotProduced;
  double target_el_rate_dps = kNotProduced;
  double error_deg = kNotProduced;
  // Joints and commands.
  double az_joint_deg = kNotProduced;
  double el_joint_deg = kNotProduced;
  double az_command_rate_dps = kNotProduced;
  double el_command_deg = kNotProduced;
};

}  // namespace pointing::app
