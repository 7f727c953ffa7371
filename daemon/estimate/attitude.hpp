#pragma once
// What an attitude estimator reports, and the interface both estimators implement so the app can
// select `baseline = "paper"` or `"ours"` (daemon/estimate/README.md). Frames: daemon/common/README.md.
#include <cstdint>

#include <Eigen/Geometry>

#include "daemon/estimate/accel_calibration.hpp"
#include "daemon/estimate/mag_calibration.hpp"
#include "daemon/estimate/star_camera_reference.hpp"
#include "drivers/common/samples.hpp"

namespace pointing::estimate {

struct AttitudeEstimate {
  std::int64_t t_mono_ns = 0;  // time of the last IMU sample folded in
  Eigen::Quaterniond q_elev_to_ned = Eigen::Quaterniond::Identity();
  double boresight_az_rad = 0.0;                                   // true north through east, [0, 2π)
  double boresight_el_rad = 0.0;                                   // above the horizontal
  Eigen::Vector3d gyro_bias_rps = Eigen::Vector3d::Zero();         // elevation-frame axes
  double gyro_bias_sigma_rps = 0.0;                                // RMS over the three axes
  Eigen::Vector3d gyro_bias_drift_rps2 = Eigen::Vector3d::Zero();  // d(bias)/dt (0 if not modelled)
  double temp_c = 0.0;                                             // die temperature of the last IMU sample
  // 1σ confidence: tilt = RMS of the two horizontal rotation error components, heading = rotation
  // about NED down. NaN when the estimator does not model it (the paper baseline's heading).
  double sigma_tilt_rad = 0.0;
  double sigma_heading_rad = 0.0;
  bool initialised = false;     // a first accelerometer tilt has been taken
  bool heading_valid = false;   // a magnetometer sample has set the heading
  bool accel_rejected = false;  // the last accelerometer sample was not used (|a| gate)
  std::uint32_t accel_rejected_count = 0;
  std::uint32_t mag_rejected_count = 0;
  double accel_disturbance_rad = 0.0;  // RMS accelerometer-vs-gyro disagreement (sway), slow average
  // The field model the estimator is using now (so the status shows what reached it, not what the sky
  // layer published): declination (the WMM's, or the paper's constant), and the inclination it takes
  // the field's direction against; NaN when it uses none.
  double declination_rad = 0.0;
  double inclination_rad = 0.0;
  // GPS velocity aiding (the MEKF's): whether the receiver's velocity is in use, the estimator's
  // horizontal velocity (north, east), and how much later than configured the receiver's velocity
  // was found to be.
  bool velocity_aided = false;
  Eigen::Vector2d velocity_ne_mps = Eigen::Vector2d::Zero();
  double gps_extra_latency_s = 0.0;
  StarCameraCounters star_camera{};  // the star camera's solutions so far (the MEKF's)
  bool at_rest = false;  // the IMU stands still: the zero-rate model holds the attitude (the MEKF's)
};

enum class ImuUpdate : std::uint8_t { ok, initialised, accel_rejected, bad_dt, superseded };
// The step since the previous IMU sample, from the samples' own times (advances last_t_ns); 0 when
// it is not usable (not increasing, or a gap beyond max_dt_s): both filters then skip the sample.
inline double sample_step_s(std::int64_t& last_t_ns, std::int64_t t_ns, double max_dt_s) {
  const double dt_s = 1e-9 * static_cast<double>(t_ns - last_t_ns);
  last_t_ns = t_ns;
  return dt_s > 0.0 && dt_s <= max_dt_s ? dt_s : 0.0;
}

enum class MagUpdate : std::uint8_t {
  ok,
  heading_initialised,
  overflow,
  not_initialised,
  field_rejected,
  innovation_rejected,
  superseded,  // not used: the star camera's recent solutions hold the heading (star_camera_reference.hpp)
};

class AttitudeEstimator {
 public:
  virtual ~AttitudeEstimator() = default;
  // Gyro propagation to the sample's time, then the accelerometer as gravity reference (when the
  // estimator trusts it). Samples in chip axes, time from the sample (never arrival time).
  virtual ImuUpdate update_imu(const ImuSample& sample) = 0;
  // Magnetometer sample of the azimuth-frame compass; el_joint_rad is the elevation joint angle at
  // the sample's time (rotates the azimuth frame into the elevation frame).
  virtual MagUpdate update_mag(const MagSample& sample, double el_joint_rad) = 0;
  // Magnetic declination (true − magnetic heading), east positive, from the sky layer's WMM.
  virtual void set_declination_rad(double declination_rad) = 0;
  // Magnetic inclination (dip, down positive) from the same WMM, for an estimator that uses the field's
  // full direction as a tilt reference; the paper's uses the heading alone and ignores it.
  virtual void set_inclination_rad(double /*inclination_rad*/) {}
  // The six-position accelerometer calibration (a property of the sensor, so both estimators take it:
  // the paper's own sensors were calibrated, its ref. Sreejith14). Allocation-free (RT loop).
  virtual void set_accel_correction(const AccelCorrection& correction) = 0;
  // A gyro bias measured independently (the start-up still capture or the persisted, temperature-tagged
  // value), with its 1σ per axis, for an estimator with bias states; the paper's learns its own.
  virtual void set_gyro_bias(const Eigen::Vector3d& /*bias_rps*/, double /*sigma_rps*/) {}
  // A new magnetometer calibration (hard and soft iron) from the calibration turn, for an estimator
  // that corrects the field: both do (the paper calibrated its magnetometer too).
  virtual void set_mag_calibration(const MagCalibration& /*calibration*/) {}
  // The gimbal joints now, for an estimator that models the payload (base) frame; the paper's ignores them.
  virtual void set_gimbal_joints(double /*az_joint_rad*/, double /*el_joint_rad*/) {}
  // The GPS receiver's horizontal velocity (north, east), valid at t_fix_mono_ns, for an estimator that
  // reads its accelerometer as a specific force; the paper's ignores it.
  virtual void aid_gps_velocity(std::int64_t /*t_fix_mono_ns*/, double /*north_mps*/, double /*east_mps*/) {}
  // A star camera's attitude solution at its exposure time, for an estimator that takes an absolute
  // attitude; the paper's ignores it.
  virtual StarUpdate aid_star_camera(const StarAttitude& /*solution*/) { return StarUpdate::unsupported; }
  virtual AttitudeEstimate estimate() const = 0;
};

}  // namespace pointing::estimate
