#pragma once
// The default attitude filter: a multiplicative EKF on the elevation frame's attitude q_elev_to_ned,
// with the gyro bias and its drift, the magnetometer's direction offset and the horizontal velocity
// as states (the error-state layout: mekf_state.hpp).
//
// - Propagation: gyro (chip → elevation frame by the mounting rotation) minus bias; process noise from
//   the datasheet angle random walk, the bias random walk, and the gyro scale tolerance over a fast
//   turn (so a spin or a slew widens the covariance and the references pull the attitude back
//   quickly, while sway does not); during and just after a fast turn the bias is held (a Schmidt
//   update, MekfConfig::gyro_bias_hold_*).
// - References, each a unit that produces a residual, its Jacobian, its noise and its gate
//   (measurement.hpp), applied by one generic update (apply):
//   gravity with its adaptive noise (gravity_reference.hpp) after the pendulum notch
//   (pendulum_notch.hpp); the magnetometer's heading (heading_reference.hpp) and field direction
//   (field_direction_reference.hpp); the GPS velocity (gps_velocity_reference.hpp); the zero-rate
//   update at rest (zero_rate_reference.hpp, with rest_detector.hpp).
// - At rest the attitude is held instead of integrating the gyro's noise (a gyro-integrating filter
//   cannot beat the Riccati bound of its ARW), and a rest its reference tests end is undone (it may
//   have been a slow steady turn, which a bias would then hold).
// No allocation in the per-sample path (fixed-size Eigen types only).
#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Dense>

#include "daemon/estimate/accel_calibration.hpp"
#include "daemon/estimate/attitude.hpp"
#include "daemon/estimate/field_direction_reference.hpp"
#include "daemon/estimate/gps_velocity_reference.hpp"
#include "daemon/estimate/gravity_reference.hpp"
#include "daemon/estimate/heading_reference.hpp"
#include "daemon/estimate/mag_calibration.hpp"
#include "daemon/estimate/measurement.hpp"
#include "daemon/estimate/mekf_config.hpp"
#include "daemon/estimate/mekf_state.hpp"
#include "daemon/estimate/pendulum_notch.hpp"
#include "daemon/estimate/rest_detector.hpp"
#include "daemon/estimate/star_camera_reference.hpp"

namespace pointing::estimate {

enum class VelocityUpdate : std::uint8_t { ok, initialised, disabled, not_initialised, rejected };

class Mekf final : public AttitudeEstimator {
 public:
  explicit Mekf(const MekfConfig& config = {});
  ImuUpdate update_imu(const ImuSample& sample) override;
  MagUpdate update_mag(const MagSample& sample, double el_joint_rad) override;
  void set_declination_rad(double declination_rad) override { config_.declination_rad = declination_rad; }
  void set_inclination_rad(double inclination_rad) override {
    inclination_rad_ = inclination_rad;
    inclination_valid_ = std::isfinite(inclination_rad) && std::abs(inclination_rad) < std::numbers::pi / 2.0;
  }
  AttitudeEstimate estimate() const override;
  // The receiver's horizontal velocity, valid at t_fix_mono_ns.
  VelocityUpdate update_gps_velocity(std::int64_t t_fix_mono_ns, double north_mps, double east_mps);
  void aid_gps_velocity(std::int64_t t_fix_mono_ns, double north_mps, double east_mps) override {
    update_gps_velocity(t_fix_mono_ns, north_mps, east_mps);
  }

  // A star camera's solution, valid at its exposure (star_camera_reference.hpp).
  StarUpdate update_star_camera(const StarAttitude& solution);
  StarUpdate aid_star_camera(const StarAttitude& solution) override { return update_star_camera(solution); }

  // Start from a known bias (start-up capture or the persisted, temperature-tagged value).
  void set_gyro_bias(const Eigen::Vector3d& bias_rps, double sigma_rps) override;
  // Expected field strength for the |B| gate; 0 disables the gate. A valid calibration with a field
  // strength sets it to that (at construction and in set_mag_calibration): its corrected samples are
  // scaled to it.
  void set_expected_field_ut(double field_ut) { expected_field_ut_ = field_ut; }
  // A new calibration invalidates the heading the filter built on the old one (the calibration
  // turn itself was flown on the uncorrected field): the next magnetometer sample re-initialises
  // the heading from the corrected field instead of creeping in through the innovation gate.
  // The field direction's offset was the old calibration's: back to its prior.
  void set_mag_calibration(const MagCalibration& calibration) override;
  // A new accelerometer calibration moves the gravity reference by up to its offset change (50 mg is
  // 2.9°): the attitude variance is widened by that much so the tilt follows in a few updates instead
  // of at the tilt loop's pace, and the adaptive R's innovation average restarts (it measured the old
  // reference's errors, not sway). Allocation-free (RT loop).
  void set_accel_correction(const AccelCorrection& correction) override;
  // The gimbal joints now (azimuth from the MX-28 encoder, elevation as commanded): they turn the
  // elevation frame into the payload's, where the pendulum notch works. Unset: both 0.
  void set_gimbal_joints(double az_joint_rad, double el_joint_rad) override {
    az_joint_rad_ = az_joint_rad;
    el_joint_rad_ = el_joint_rad;
  }

 private:
  using MatP = mekf::CovarianceMatrix;
  using VecX = mekf::StateVector;

  // The one generic update: S = H·P·Hᵀ + R, the measurement's gate, the gain K = P·Hᵀ·S⁻¹ within the
  // measurement's limits and the bias hold, the correction, and P in Joseph form.
  template <int M, mekf::StateBlock B>
  mekf::UpdateResult apply(const mekf::Measurement<M, B>& m);
  template <int M>
  void limit_gain(mekf::Gain<M>& k, const mekf::GainLimits& limits) const;
  // Zeroes the bias, drift and field-offset rows of a gain while the bias is held.
  template <int M>
  void hold_bias_rows(mekf::Gain<M>& k) const;
  template <int M>
  void joseph_update(const mekf::Gain<M>& k, const mekf::Gain<M>& pht, const Eigen::Matrix<double, M, M>& s);
  void apply_correction(const VecX& dx);

  void initialise_from_accel(const Eigen::Vector3d& up_body);
  // The rest detector's step; undoes a rest a reference test ended, and turns the attitude by the
  // samples held as rest while a motion began.
  RestStep track_rest(const Eigen::Vector3d& gyro_rps, const Eigen::Vector3d& accel_mps2, double dt_s);
  // Attitude, bias, velocity and covariance to the sample's time (omega: the rate the attitude turns).
  void propagate(const Eigen::Vector3d& omega_rps, const Eigen::Vector3d& accel_mps2, double dt_s,
                 bool at_rest, std::int64_t t_ns);
  Eigen::Matrix<double, 2, 3> propagate_velocity(const Eigen::Vector3d& accel_mps2, double dt_s,
                                                 std::int64_t t_ns);
  // gyro_integrated false: at rest the attitude was held, so its error takes no bias term.
  void propagate_covariance(const Eigen::Matrix3d& a, const Eigen::Matrix<double, 2, 3>& g, double dt_s,
                            bool gyro_integrated);
  void add_process_noise(double dt_s, bool at_rest, std::int64_t t_ns);
  // The gyro scale error of a fast turn, and the bias hold it starts.
  void track_fast_turn(const Eigen::Vector3d& omega_rps, double dt_s, std::int64_t t_ns);
  // At rest, a still span's gyro mean is the bias.
  void update_rest_bias(const RestStep& rest, std::int64_t t_ns);
  // A rest its reference tests ended: perhaps a slow steady motion all along. The bias goes back to
  // what it was before the rest, and the attitude is reopened by what the rest may have missed.
  void undo_rest();
  // The rest detector's view of the accelerometer's |a| tolerance, for the current calibration.
  void set_rest_norm_tolerance();
  ImuUpdate update_gravity(const Eigen::Vector3d& up_meas, double dt_s, std::int64_t t_ns);

  MagUpdate initialise_heading(const FieldSample& field, double innovation_rad);
  MagUpdate update_heading(const FieldSample& field, double innovation_rad, double el_joint_rad);
  void update_field_direction(const FieldSample& field, double el_joint_rad);
  void reset_field_offset();
  void reset_field_offset_variance();
  void park_velocity();

  bool bias_held(std::int64_t t_ns) const { return t_ns < bias_hold_until_ns_; }

  MekfConfig config_;
  // Nominal state.
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d bias_rps_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d drift_rps2_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d field_offset_ = Eigen::Vector3d::Zero();  // unit-field offset, azimuth frame
  Eigen::Vector2d velocity_ne_mps_ = Eigen::Vector2d::Zero();
  MatP p_ = MatP::Zero();

  // References.
  GravityReference gravity_;
  PendulumNotch notch_;
  FieldOffsetTurn field_offset_turn_;
  GpsVelocityReference gps_velocity_;
  RestDetector rest_;
  StarCameraReference star_camera_;

  double expected_field_ut_ = 0.0;
  std::int64_t last_t_ns_ = 0;
  std::int64_t bias_hold_until_ns_ = 0;                           // the bias is held until then (a fast turn)
  Eigen::Vector3d turned_rad_ = Eigen::Vector3d::Zero();          // net angle per body axis in this turn
  Eigen::Vector3d turn_excursion_rad_ = Eigen::Vector3d::Zero();  // its largest |value| so far
  double temp_c_ = 0.0;
  bool initialised_ = false;
  bool heading_valid_ = false;
  bool accel_rejected_ = false;
  bool bias_preset_ = false;
  double bias_preset_sigma_rps_ = 0.0;
  // The preset itself and when it was given (a new accelerometer calibration returns to it).
  Eigen::Vector3d preset_bias_rps_ = Eigen::Vector3d::Zero();
  std::int64_t preset_at_ns_ = 0;
  std::uint32_t accel_rejected_count_ = 0;
  std::uint32_t mag_rejected_count_ = 0;
  int mag_consecutive_rejects_ = 0;
  double az_joint_rad_ = 0.0;
  double el_joint_rad_ = 0.0;
  double inclination_rad_ = 0.0;
  bool inclination_valid_ = false;
  // The bias and its covariance when the rest began, and when (undo_rest).
  Eigen::Vector3d rest_entry_bias_rps_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rest_entry_bias_cov_ = Eigen::Matrix3d::Zero();
  std::int64_t rest_entry_ns_ = 0;
};

}  // namespace pointing::estimate
