#include "daemon/estimate/mekf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "daemon/estimate/frames.hpp"
#include "daemon/estimate/zero_rate_reference.hpp"

namespace pointing::estimate {
namespace {

using mekf::kAttitude;
using mekf::kBias;
using mekf::kDrift;
using mekf::kFieldOffset;
using mekf::kVelocity;

// The |B| gate's expected strength from a calibration: the field its corrected samples are scaled to
// (the WMM F for the daemon's fits), or 0 (gate off) when it does not say.
double calibrated_field_ut(const MagCalibration& calibration) {
  return calibration.valid && calibration.field_ut > 0.0 ? calibration.field_ut : 0.0;
}

// The rest detector on the filter's own noise figures (the gyro shares the accelerometer's DLPF
// setting, MPU-9150 CONFIG.DLPF_CFG).
RestDetectorConfig rest_config(const MekfConfig& c) {
  RestDetectorConfig r;
  r.gyro_density_rps_rthz = c.gyro_noise_density_rps_rthz;
  r.accel_density_g_rthz = c.accel_noise_density_g_rthz;
  r.dlpf_hz = c.accel_dlpf_hz;
  r.mag_noise_ut = c.mag_noise_ut;
  return r;
}

bool passes(const mekf::Gate& gate, const auto& residual, const auto& s) {
  switch (gate.kind) {
    case mekf::Gate::Kind::none:
      return true;
    case mekf::Gate::Kind::residual_norm:
      return !(residual.norm() > std::max(gate.sigmas * std::sqrt(gate.trace_share * s.trace()), gate.floor));
    case mekf::Gate::Kind::mahalanobis:
      return !(residual.dot(s.ldlt().solve(residual)) > gate.sigmas * gate.sigmas &&
               residual.norm() > gate.floor);
  }
  return true;
}

// The variance of a uniform heading over a turn.
constexpr double kUnknownHeadingVariance = std::numbers::pi * std::numbers::pi / 3.0;

}  // namespace

Mekf::Mekf(const MekfConfig& config) : config_(config), gravity_(config), rest_(rest_config(config)) {
  expected_field_ut_ = calibrated_field_ut(config_.mag_calibration);
  set_rest_norm_tolerance();
}

// --- The generic update.

template <int M, mekf::StateBlock B>
mekf::UpdateResult Mekf::apply(const mekf::Measurement<M, B>& m) {
  const mekf::Gain<M> pht = mekf::cols<B>(p_) * m.h.transpose();
  const Eigen::Matrix<double, M, M> s = m.h * mekf::rows<B>(pht) + m.r;
  if (!passes(m.gate, m.residual, s)) return mekf::UpdateResult::gated;
  mekf::Gain<M> k;
  if constexpr (M == 1) {
    k = pht / s(0, 0);
  } else {
    k = pht * s.inverse();
  }
  limit_gain<M>(k, m.limits);
  hold_bias_rows<M>(k);
  apply_correction(k * m.residual);
  joseph_update<M>(k, pht, s);
  return mekf::UpdateResult::applied;
}

template <int M>
void Mekf::limit_gain(mekf::Gain<M>& k, const mekf::GainLimits& limits) const {
  const Eigen::Vector3d& d = limits.down_body;
  switch (limits.attitude) {
    case mekf::GainLimits::Attitude::full:
      break;
    case mekf::GainLimits::Attitude::heading_only:
      if constexpr (M == 1) {
        mekf::rows<kAttitude>(k) = d * d.dot(mekf::rows<kAttitude>(k));
      } else {
        mekf::rows<kAttitude>(k) = (d * d.transpose() * mekf::rows<kAttitude>(k)).eval();
      }
      break;
    case mekf::GainLimits::Attitude::tilt_only:
      mekf::rows<kAttitude>(k) =
          ((Eigen::Matrix3d::Identity() - d * d.transpose()) * mekf::rows<kAttitude>(k)).eval();
      break;
  }
  if (!limits.velocity) mekf::rows<kVelocity>(k).setZero();
}

template <int M>
void Mekf::hold_bias_rows(mekf::Gain<M>& k) const {
  if (bias_held(last_t_ns_)) mekf::rows<mekf::kHeldByBiasHold>(k).setZero();
}

template <int M>
void Mekf::joseph_update(const mekf::Gain<M>& k, const mekf::Gain<M>& pht,
                         const Eigen::Matrix<double, M, M>& s) {
  // Joseph form (I − K·H)·P·(I − K·H)ᵀ + K·R·Kᵀ, expanded with U = P·Hᵀ and S = H·P·Hᵀ + R:
  // P − K·Uᵀ − U·Kᵀ + K·S·Kᵀ. Exact for any gain (the magnetometer's are projected, not optimal).
  const mekf::Gain<M> ks = k * s;
  p_ += ks * k.transpose() - k * pht.transpose() - pht * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
}

void Mekf::apply_correction(const VecX& dx) {
  q_ = (q_ * quat_exp(mekf::segment<kAttitude>(dx))).normalized();
  bias_rps_ += mekf::segment<kBias>(dx);
  drift_rps2_ += mekf::segment<kDrift>(dx);
  field_offset_ += mekf::segment<kFieldOffset>(dx);
  velocity_ne_mps_ += mekf::segment<kVelocity>(dx);
}

// --- Settings.

void Mekf::set_rest_norm_tolerance() {
  // GyroBiasCapture's 2 % of a calibrated accelerometer, wider by what an uncalibrated chip may read.
  rest_.set_accel_norm_tol(0.02 + (config_.accel_correction.calibrated ? 0.0 : kUncalibratedAccelNormError));
}

void Mekf::set_mag_calibration(const MagCalibration& calibration) {
  config_.mag_calibration = calibration;
  expected_field_ut_ = calibrated_field_ut(calibration);
  heading_valid_ = false;
  reset_field_offset();
}

void Mekf::reset_field_offset() {
  field_offset_.setZero();
  reset_field_offset_variance();
}

void Mekf::reset_field_offset_variance() {
  const double sigma = config_.mag_direction_offset_sigma_rad;
  mekf::reset_block<kFieldOffset>(p_, Eigen::Matrix3d::Identity() * sigma * sigma);
}

void Mekf::set_gyro_bias(const Eigen::Vector3d& bias_rps, double sigma_rps) {
  bias_rps_ = bias_rps;
  bias_preset_ = true;
  bias_preset_sigma_rps_ = sigma_rps;
  preset_bias_rps_ = bias_rps;
  preset_at_ns_ = last_t_ns_;
  // The new bias comes from an independent measurement: its error is uncorrelated with the attitude
  // error. Leaving the old (prior-sized) cross-covariance beside a tiny bias variance would make P
  // indefinite and the filter diverge.
  mekf::reset_block<kBias>(p_, Eigen::Matrix3d::Identity() * sigma_rps * sigma_rps);
}

void Mekf::set_accel_correction(const AccelCorrection& correction) {
  // Bound on the gravity direction's move: the offset change over 1 g plus the largest gain change.
  const double shift_rad =
      (correction.offset_mps2 - config_.accel_correction.offset_mps2).norm() / config_.gravity_mps2 +
      (correction.gain - config_.accel_correction.gain).cwiseAbs().maxCoeff();
  config_.accel_correction = correction;
  set_rest_norm_tolerance();
  if (!initialised_) return;
  mekf::block<kAttitude, kAttitude>(p_) += Eigen::Matrix3d::Identity() * shift_rad * shift_rad;
  // The bias states were learned against the old gravity reference: a payload turned through poses
  // (the six-position procedure itself) saw its offsets as a moving tilt, which the bias states
  // partly absorbed.
  if (bias_preset_) {
    // A still capture (or the persisted value) is an independent measurement that never saw the
    // accelerometer: go back to it, with the bias's random walk since then on its variance. (Merely
    // widening the bias would turn the bias hold off, and the slews after the procedure would teach
    // the bias their scale error.)
    const double sigma0 = bias_preset_sigma_rps_;
    const std::int64_t preset_at_ns = preset_at_ns_;
    const double elapsed_s = std::max(0.0, static_cast<double>(last_t_ns_ - preset_at_ns) * 1e-9);
    const double walk = config_.gyro_bias_walk_rps_rts;
    set_gyro_bias(preset_bias_rps_, std::sqrt(sigma0 * sigma0 + walk * walk * elapsed_s));
    bias_preset_sigma_rps_ = sigma0;  // the preset keeps its own figures for a later calibration
    preset_at_ns_ = preset_at_ns;
  } else {
    // No independent value: widen the tilt-axis components by the rate that error could imply at the
    // tilt loop's floor, so the accelerometer re-converges them at the loop's pace. Not the component
    // about the vertical: only the magnetometer observes it, and widened the heading would wander.
    const double bias_sigma = shift_rad * config_.min_tilt_natural_freq_rps;
    const Eigen::Vector3d down_body = q_.conjugate() * Eigen::Vector3d::UnitZ();
    mekf::block<kBias, kBias>(p_) +=
        (Eigen::Matrix3d::Identity() - down_body * down_body.transpose()) * bias_sigma * bias_sigma;
  }
  // The drift states took in the same errors, and a "ramp" learned over half a minute of poses means
  // nothing: back to their prior (zero, uncorrelated).
  drift_rps2_.setZero();
  mekf::reset_block<kDrift>(p_, Eigen::Matrix3d::Identity() * config_.gyro_bias_drift_sigma_rps2 *
                                    config_.gyro_bias_drift_sigma_rps2);
  gravity_.restart();
}

void Mekf::initialise_from_accel(const Eigen::Vector3d& up_body) {
  // At rest the specific force in the body is up_body = (sin θ, −sin φ cos θ, −cos φ cos θ) for
  // R = Rz(ψ)·Ry(θ)·Rx(φ); the heading ψ is left at 0 until the magnetometer sets it.
  const double pitch = std::atan2(up_body.x(), std::hypot(up_body.y(), up_body.z()));
  const double roll = std::atan2(-up_body.y(), -up_body.z());
  q_ = rot_y(pitch) * rot_x(roll);
  const double tilt_var = config_.initial_tilt_sigma_rad * config_.initial_tilt_sigma_rad;
  const Eigen::Matrix3d r = q_.toRotationMatrix();
  const Eigen::Vector3d var_ned(tilt_var, tilt_var, kUnknownHeadingVariance);
  p_.setZero();
  mekf::block<kAttitude, kAttitude>(p_) = r.transpose() * var_ned.asDiagonal() * r;  // NED prior → body error
  const double bias_sigma = bias_preset_ ? bias_preset_sigma_rps_ : config_.initial_bias_sigma_rps;
  mekf::block<kBias, kBias>(p_) = Eigen::Matrix3d::Identity() * bias_sigma * bias_sigma;
  const double drift_sigma = config_.gyro_bias_drift_sigma_rps2;
  mekf::block<kDrift, kDrift>(p_) = Eigen::Matrix3d::Identity() * drift_sigma * drift_sigma;
  reset_field_offset();
  park_velocity();
  rest_.reset();
}

// --- The IMU step.

ImuUpdate Mekf::update_imu(const ImuSample& sample) {
  const Eigen::Vector3d accel =
      config_.q_imu_chip_to_elev * config_.accel_correction.apply(to_eigen(sample.accel_mps2));
  const Eigen::Vector3d gyro = config_.q_imu_chip_to_elev * to_eigen(sample.gyro_rps);
  temp_c_ = sample.temp_c;
  const double accel_norm = accel.norm();
  const bool accel_ok = GravityReference::accepts(accel_norm, config_);
  if (!initialised_) {
    last_t_ns_ = sample.t_mono_ns;
    if (!accel_ok) return ImuUpdate::accel_rejected;  // wait for a usable gravity reference
    initialise_from_accel(accel / accel_norm);
    initialised_ = true;
    return ImuUpdate::initialised;
  }
  const double dt_s = sample_step_s(last_t_ns_, sample.t_mono_ns, config_.max_dt_s);
  if (dt_s == 0.0) return ImuUpdate::bad_dt;

  const RestStep rest = track_rest(gyro, accel, dt_s);
  const bool at_rest = rest_.at_rest();
  // At rest the true rate is zero and the attitude is held.
  const Eigen::Vector3d omega = at_rest ? Eigen::Vector3d::Zero() : Eigen::Vector3d(gyro - bias_rps_);
  propagate(omega, accel, dt_s, at_rest, sample.t_mono_ns);
  if (field_offset_turn_.turned_past_limit(q_, config_)) reset_field_offset_variance();
  track_fast_turn(omega, dt_s, sample.t_mono_ns);
  update_rest_bias(rest, sample.t_mono_ns);

  accel_rejected_ = !accel_ok;
  if (!accel_ok) {
    ++accel_rejected_count_;
    return ImuUpdate::accel_rejected;
  }
  // The sky holds the tilt as it holds the heading: the accelerometer's offsets and the IMU's
  // mounting against the boresight are biases its white-noise model cannot carry.
  if (star_camera_.holds_attitude(sample.t_mono_ns, config_.star_camera)) return ImuUpdate::superseded;
  return update_gravity(accel / accel_norm, dt_s, sample.t_mono_ns);
}

RestStep Mekf::track_rest(const Eigen::Vector3d& gyro_rps, const Eigen::Vector3d& accel_mps2, double dt_s) {
  if (!config_.rest_detection) return RestStep{};
  const double bias_sigma_rps = std::sqrt(std::max(0.0, mekf::variances<kBias>(p_).maxCoeff()));
  const RestStep rest = rest_.update(gyro_rps, bias_rps_, bias_sigma_rps, accel_mps2 / config_.gravity_mps2,
                                     az_joint_rad_, el_joint_rad_, dt_s);
  if (rest.event == RestEvent::left && rest.by_reference_test) undo_rest();
  if (rest.event == RestEvent::left && rest.skipped_samples > 0) {
    // The last samples held as rest (a motion's first, perhaps) turn the attitude now.
    const double q_angle = config_.gyro_noise_density_rps_rthz * config_.gyro_noise_density_rps_rthz * dt_s;
    q_ = (q_ * quat_exp(rest.skipped_rate_sum_rps * dt_s)).normalized();
    mekf::variances<kAttitude>(p_).array() += q_angle * rest.skipped_samples;
  }
  return rest;
}

void Mekf::undo_rest() {
  // A steady turn slower than the bias was known reads as a bias: learned, it would be confidently
  // wrong, and the heading would run off at that rate after the rest. The value from before the rest
  // is an independent one (uncorrelated with what the rest did to the attitude), walked since.
  const double walk = config_.gyro_bias_walk_rps_rts;
  const double elapsed_s = std::max(0.0, 1e-9 * static_cast<double>(last_t_ns_ - rest_entry_ns_));
  bias_rps_ = rest_entry_bias_rps_;
  mekf::reset_block<kBias>(p_, rest_entry_bias_cov_ + Eigen::Matrix3d::Identity() * walk * walk * elapsed_s);
  // The attitude held while that motion went on: open it by what the reference tests may have missed.
  const RestDetectorConfig& rc = rest_.config();
  const Eigen::Matrix3d r = q_.toRotationMatrix();
  const Eigen::Vector3d var_ned(rc.missed_tilt_rad * rc.missed_tilt_rad,
                                rc.missed_tilt_rad * rc.missed_tilt_rad,
                                rc.missed_turn_rad * rc.missed_turn_rad);
  mekf::block<kAttitude, kAttitude>(p_) += r.transpose() * var_ned.asDiagonal() * r;
}

void Mekf::propagate(const Eigen::Vector3d& omega_rps, const Eigen::Vector3d& accel_mps2, double dt_s,
                     bool at_rest, std::int64_t t_ns) {
  // δθ̇ = −[ω×]δθ − δb − n_g, δḃ = n_b (body-frame error, q_true = q ⊗ δq); at rest δθ̇ = n_rest.
  const Eigen::Quaterniond dq = quat_exp(omega_rps * dt_s);
  q_ = (q_ * dq).normalized();
  star_camera_.add_increment(dq, t_ns);
  bias_rps_ += drift_rps2_ * dt_s;
  const Eigen::Matrix<double, 2, 3> g_velocity = propagate_velocity(accel_mps2, dt_s, t_ns);
  // δθ' = R(dq)ᵀ·δθ − dt·δb − ½dt²·δḃ, δb' = δb + dt·δḃ, δḃ' = δḃ, δv' = δv + G·δθ: P' = Φ·P·Φᵀ.
  propagate_covariance(dq.toRotationMatrix().transpose(), g_velocity, dt_s, !at_rest);
  add_process_noise(dt_s, at_rest, t_ns);
}

Eigen::Matrix<double, 2, 3> Mekf::propagate_velocity(const Eigen::Vector3d& accel_mps2, double dt_s,
                                                     std::int64_t t_ns) {
  // v̇ = R·f + g, so δv̇ = −R̂·[f×]·δθ (f_true = R̂(I + [δθ×])·f). The accelerometer's |a| gate does
  // not apply: an INS uses every specific force.
  if (!gps_velocity_.tracking()) return Eigen::Matrix<double, 2, 3>::Zero();
  const Eigen::Matrix3d r_hat = q_.toRotationMatrix();
  const Eigen::Vector3d f_ned = r_hat * accel_mps2;
  const Eigen::Vector2d dv_ne_mps = dt_s * f_ned.head<2>();  // gravity has no horizontal part
  velocity_ne_mps_ += dv_ne_mps;
  gps_velocity_.add_increment(dv_ne_mps, t_ns);
  return -dt_s * (r_hat * skew(accel_mps2)).topRows<2>();
}

void Mekf::propagate_covariance(const Eigen::Matrix3d& a, const Eigen::Matrix<double, 2, 3>& g, double dt_s,
                                bool gyro_integrated) {
  // Φ = [A −dt·I −½dt²·I 0 0; 0 I dt·I 0 0; 0 0 I 0 0; 0 0 0 I 0; G 0 0 0 I]. Rows first (M = Φ·P), then
  // columns (P' = M·Φᵀ): block operations instead of two full products (the filter's cost,
  // estimate_bench). The velocity rows take the attitude rows from before their own update (Euler).
  // Held at rest, the attitude's row is the identity: A = I and no bias terms.
  using mekf::cols;
  using mekf::rows;
  const double c = 0.5 * dt_s * dt_s;
  const bool velocity = gps_velocity_.tracking();
  if (velocity) rows<kVelocity>(p_) += g * rows<kAttitude>(p_);
  if (gyro_integrated)
    rows<kAttitude>(p_) = a * rows<kAttitude>(p_) - dt_s * rows<kBias>(p_) - c * rows<kDrift>(p_);
  rows<kBias>(p_) += dt_s * rows<kDrift>(p_);
  if (velocity) cols<kVelocity>(p_) += cols<kAttitude>(p_) * g.transpose();
  if (gyro_integrated)
    cols<kAttitude>(p_) = cols<kAttitude>(p_) * a.transpose() - dt_s * cols<kBias>(p_) - c * cols<kDrift>(p_);
  cols<kBias>(p_) += dt_s * cols<kDrift>(p_);
}

void Mekf::add_process_noise(double dt_s, bool at_rest, std::int64_t t_ns) {
  const double q_angle = config_.gyro_noise_density_rps_rthz * config_.gyro_noise_density_rps_rthz * dt_s;
  const double rest_noise = config_.rest_rate_noise_rps_rthz;
  const double q_bias = config_.gyro_bias_walk_rps_rts * config_.gyro_bias_walk_rps_rts * dt_s;
  const double q_drift = config_.gyro_bias_drift_walk_rps2_rts * config_.gyro_bias_drift_walk_rps2_rts * dt_s;
  mekf::variances<kAttitude>(p_).array() += at_rest ? rest_noise * rest_noise * dt_s : q_angle;
  mekf::variances<kBias>(p_).array() += q_bias;
  mekf::variances<kDrift>(p_).array() += q_drift;
  // The field direction's offset walks slowly.
  const double walk = config_.mag_direction_offset_walk_rps_rts;
  mekf::variances<kFieldOffset>(p_).array() += walk * walk * dt_s;
  if (!gps_velocity_.tracking()) return;
  const double q_v = config_.velocity_walk_mps2_rthz * config_.velocity_walk_mps2_rthz * dt_s;
  mekf::variances<kVelocity>(p_).array() += q_v;
  if (gps_velocity_.timed_out(t_ns, config_)) park_velocity();
}

void Mekf::track_fast_turn(const Eigen::Vector3d& omega_rps, double dt_s, std::int64_t t_ns) {
  // A scale error is systematic: after turning Φ about a body axis the attitude is off by up to σ_s·Φ,
  // so the variance grows as (σ_s·Φ)², not linearly as white noise would. Φ counts over the bias
  // hold: from the turn's start to gyro_bias_hold_s after its end. Below the hold rate (the sway)
  // nothing is added, or the sway would come in through the accelerometer. Φ is the net (signed) turn
  // per body axis, and the variance follows its largest excursion: turning back undoes a scale error,
  // so a servo's jitter as it settles after the turn adds nothing.
  const double rate = omega_rps.norm();
  // Only a bias known better than the scale error could corrupt it is held (a start on an unknown
  // bias, up to 20 °/s, reads as a fast turn and must still learn it).
  const double bias_sigma_max = std::sqrt(std::max(0.0, mekf::variances<kBias>(p_).maxCoeff()));
  if (rate > config_.gyro_bias_hold_rate_rps && config_.gyro_scale_sigma * rate > 3.0 * bias_sigma_max) {
    bias_hold_until_ns_ = t_ns + static_cast<std::int64_t>(config_.gyro_bias_hold_s * 1e9);
  }
  if (!bias_held(t_ns)) {
    turned_rad_.setZero();
    turn_excursion_rad_.setZero();
    return;
  }
  turned_rad_ += omega_rps * dt_s;
  const Eigen::Vector3d excursion = turned_rad_.cwiseAbs().cwiseMax(turn_excursion_rad_);
  const double s2 = config_.gyro_scale_sigma * config_.gyro_scale_sigma;
  mekf::variances<kAttitude>(p_) += s2 * (excursion.cwiseAbs2() - turn_excursion_rad_.cwiseAbs2());
  turn_excursion_rad_ = excursion;
}

void Mekf::update_rest_bias(const RestStep& rest, std::int64_t t_ns) {
  if (rest.event == RestEvent::entered) {
    rest_entry_bias_rps_ = bias_rps_;
    rest_entry_bias_cov_ = mekf::block<kBias, kBias>(p_);
    rest_entry_ns_ = t_ns;
  }
  if (rest.event == RestEvent::entered || rest.event == RestEvent::still_block)
    apply(zero_rate_measurement(rest.gyro_mean_rps, bias_rps_, rest.gyro_mean_sigma_rps));
}

ImuUpdate Mekf::update_gravity(const Eigen::Vector3d& up_meas, double dt_s, std::int64_t t_ns) {
  const bool in_fast_turn = bias_held(t_ns);
  const bool aided = gps_velocity_.tracking();
  const Eigen::Vector3d up_pred = GravityReference::predicted_up(q_);
  Eigen::Vector3d residual = up_meas - up_pred;
  if (PendulumNotch::active(config_, aided)) {
    const Eigen::Matrix3d r_elev_to_base = (rot_z(az_joint_rad_) * rot_y(el_joint_rad_)).toRotationMatrix();
    residual = notch_.remove_swing(residual, r_elev_to_base, dt_s, gravity_.updates(),
                                   gravity_.noise_variance(), in_fast_turn, config_);
  }
  apply(gravity_.measure(residual, up_pred, mekf::block<kAttitude, kAttitude>(p_), dt_s, aided, in_fast_turn,
                         config_));
  return ImuUpdate::ok;
}

// --- The magnetometer.

MagUpdate Mekf::update_mag(const MagSample& sample, double el_joint_rad) {
  if (sample.overflow) {
    ++mag_rejected_count_;
    return MagUpdate::overflow;
  }
  if (!initialised_) return MagUpdate::not_initialised;
  const Eigen::Vector3d m_az =
      config_.q_mag_chip_to_az * config_.mag_calibration.apply(to_eigen(sample.field_ut));
  const FieldSample field = field_sample(m_az, el_joint_rad, q_);
  if (expected_field_ut_ > 0.0 &&
      std::abs(field.field_ut / expected_field_ut_ - 1.0) > config_.mag_field_gate) {
    ++mag_rejected_count_;
    return MagUpdate::field_rejected;  // a servo current or a nearby magnet, not the Earth's field
  }
  if (config_.rest_detection) rest_.add_mag(field.m_elev);  // a turn about the vertical ends a rest
  if (field.horizontal_ut < config_.mag_min_horizontal_ut) {
    ++mag_rejected_count_;
    return MagUpdate::field_rejected;
  }
  // While the star camera's solutions keep coming, the sky's heading supersedes the compass's: the
  // field's anomaly and the gondola's iron are a bias that the magnetometer's white-noise model cannot
  // carry, and its samples would pull the heading off by that bias between two solutions.
  if (star_camera_.holds_attitude(sample.t_mono_ns, config_.star_camera)) return MagUpdate::superseded;
  const double innovation_rad = heading_innovation_rad(field, config_.declination_rad);
  if (!heading_valid_) return initialise_heading(field, innovation_rad);
  return update_heading(field, innovation_rad, el_joint_rad);
}

MagUpdate Mekf::initialise_heading(const FieldSample& field, double innovation_rad) {
  q_ = (rot_z(innovation_rad) * q_).normalized();
  heading_valid_ = true;
  // The turn so far no longer counts: its heading error went with the old heading, so what this
  // turn adds from here (the slew back after the magnetometer spin) widens from zero.
  turned_rad_.setZero();
  turn_excursion_rad_.setZero();
  // The heading now rests on this one sample: its variance is that sample's, not whatever the
  // filter believed before (else a new calibration's first, noisy sample would be held for tens of
  // seconds). Project the old heading uncertainty out (rows and columns along NED down in the body
  // frame) and put the measurement's in.
  const Eigen::Vector3d down_body = q_.conjugate() * Eigen::Vector3d::UnitZ();
  MatP t = MatP::Identity();
  mekf::block<kAttitude, kAttitude>(t) -= down_body * down_body.transpose();
  const double sigma_heading = heading_sigma_rad(field, config_);
  p_ = t * p_ * t.transpose();
  mekf::block<kAttitude, kAttitude>(p_) +=
      (sigma_heading * sigma_heading) * down_body * down_body.transpose();
  return MagUpdate::heading_initialised;
}

MagUpdate Mekf::update_heading(const FieldSample& field, double innovation_rad, double el_joint_rad) {
  const mekf::Measurement<1, kAttitude> m = heading_measurement(field, innovation_rad, q_, config_);
  if (apply(m) == mekf::UpdateResult::gated) {
    ++mag_rejected_count_;
    if (++mag_consecutive_rejects_ >= config_.mag_reinit_after_rejects) {
      // Persistent disagreement: re-seed the heading from the next sample and reopen its variance.
      heading_valid_ = false;
      mag_consecutive_rejects_ = 0;
      const Eigen::Vector3d& down_body = m.limits.down_body;
      mekf::block<kAttitude, kAttitude>(p_) += kUnknownHeadingVariance * down_body * down_body.transpose();
    }
    return MagUpdate::innovation_rejected;
  }
  mag_consecutive_rejects_ = 0;
  update_field_direction(field, el_joint_rad);
  return MagUpdate::ok;
}

void Mekf::update_field_direction(const FieldSample& field, double el_joint_rad) {
  if (!field_direction_usable(config_, inclination_valid_)) return;
  apply(field_direction_measurement(field, el_joint_rad, q_, field_offset_, inclination_rad_, config_));
}

// --- The GPS velocity.

void Mekf::park_velocity() {
  gps_velocity_.park();
  mekf::reset_block<kVelocity>(p_, Eigen::Matrix2d::Zero());
}

VelocityUpdate Mekf::update_gps_velocity(std::int64_t t_fix_mono_ns, double north_mps, double east_mps) {
  if (!config_.gps_velocity_aiding) return VelocityUpdate::disabled;
  if (!initialised_) return VelocityUpdate::not_initialised;
  if (!std::isfinite(north_mps) || !std::isfinite(east_mps)) return VelocityUpdate::rejected;
  const Eigen::Vector2d measured(north_mps, east_mps);
  if (!gps_velocity_.tracking()) {
    // The velocity starts at the receiver's, uncorrelated.
    const double r = config_.gps_velocity_sigma_mps * config_.gps_velocity_sigma_mps;
    velocity_ne_mps_ = measured;
    mekf::reset_block<kVelocity>(p_, Eigen::Matrix2d::Identity() * r);
    gps_velocity_.start(t_fix_mono_ns);
    return VelocityUpdate::initialised;
  }
  if (apply(gps_velocity_.measure(t_fix_mono_ns, measured, velocity_ne_mps_, config_)) ==
      mekf::UpdateResult::gated) {
    // A receiver glitch, or (if it persists) a velocity that has run off because the tilt did: start
    // the velocity over and reopen the tilt, so the fixes after pull it back.
    if (gps_velocity_.rejected(config_)) {
      park_velocity();
      const Eigen::Vector3d down_body = q_.conjugate() * Eigen::Vector3d::UnitZ();
      const double reopen = config_.gps_velocity_restart_tilt_sigma_rad;
      mekf::block<kAttitude, kAttitude>(p_) +=
          (Eigen::Matrix3d::Identity() - down_body * down_body.transpose()) * reopen * reopen;
    }
    return VelocityUpdate::rejected;
  }
  gps_velocity_.accepted(t_fix_mono_ns, measured, config_);
  return VelocityUpdate::ok;
}

StarUpdate Mekf::update_star_camera(const StarAttitude& solution) {
  if (!initialised_) return StarUpdate::not_initialised;
  const auto& w = solution.q_camera_to_ned_wxyz;
  const double q_norm = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2] + w[3] * w[3]);
  if (!std::isfinite(q_norm) || std::abs(q_norm - 1.0) > 1e-3 || !(solution.sigma_cross_rad > 0.0) ||
      !(solution.sigma_roll_rad > 0.0)) {
    return StarUpdate::bad_input;
  }
  star_camera_.seen(solution.t_exposure_mono_ns);
  Eigen::Quaterniond delta;
  if (!star_camera_.increment_since(solution.t_exposure_mono_ns, delta)) {
    star_camera_.too_old();
    return StarUpdate::too_old;
  }
  const StarCameraConfig& sc = config_.star_camera;
  const auto m = star_camera_.measure(solution, delta, q_, sc);
  if (!heading_valid_) {
    // No heading yet (or a new magnetometer calibration dropped it): the sky gives one.
    mekf::reset_block<kAttitude>(p_, Eigen::Matrix3d::Identity() * kUnknownHeadingVariance + m.r);
    heading_valid_ = true;
  }
  if (apply(m) == mekf::UpdateResult::applied) {
    star_camera_.applied(m.residual, solution.t_exposure_mono_ns);
    return StarUpdate::applied;
  }
  if (!star_camera_.gated(m.residual, m.r, sc)) return StarUpdate::gated;
  // Several refused solutions agree: the filter's attitude is wrong (a heading from an anomalous
  // field, a tilt from a cold accelerometer). Reopen it by what they say, and take this one.
  mekf::reset_block<kAttitude>(p_, Eigen::Matrix3d::Identity() * m.residual.squaredNorm() + m.r);
  star_camera_.reopened();
  apply(m);
  star_camera_.applied(m.residual, solution.t_exposure_mono_ns);
  return StarUpdate::reopened;
}

AttitudeEstimate Mekf::estimate() const {
  AttitudeEstimate e;
  e.t_mono_ns = last_t_ns_;
  e.q_elev_to_ned = q_;
  const AzEl azel = boresight_az_el(q_);
  e.boresight_az_rad = azel.az_rad;
  e.boresight_el_rad = azel.el_rad;
  e.gyro_bias_rps = bias_rps_;
  e.gyro_bias_drift_rps2 = drift_rps2_;
  e.gyro_bias_sigma_rps = std::sqrt(std::max(0.0, mekf::variances<kBias>(p_).mean()));
  e.temp_c = temp_c_;
  e.star_camera = star_camera_.counters();
  const Eigen::Matrix3d r = q_.toRotationMatrix();
  const Eigen::Matrix3d p_ned = r * mekf::block<kAttitude, kAttitude>(p_) * r.transpose();
  e.sigma_tilt_rad = std::sqrt(std::max(0.0, 0.5 * (p_ned(0, 0) + p_ned(1, 1))));
  e.sigma_heading_rad = std::sqrt(std::max(0.0, p_ned(2, 2)));
  e.initialised = initialised_;
  e.heading_valid = heading_valid_;
  e.accel_rejected = accel_rejected_;
  e.accel_rejected_count = accel_rejected_count_;
  e.mag_rejected_count = mag_rejected_count_;
  e.accel_disturbance_rad = std::sqrt(std::max(0.0, gravity_.innovation_power()));
  e.velocity_aided = gps_velocity_.tracking();
  e.velocity_ne_mps = velocity_ne_mps_;
  e.gps_extra_latency_s = gps_velocity_.extra_latency_s();
  e.at_rest = rest_.at_rest();
  e.declination_rad = config_.declination_rad;
  e.inclination_rad = inclination_valid_ && config_.mag_tilt_reference
                          ? inclination_rad_
                          : std::numeric_limits<double>::quiet_NaN();
  return e;
}

}  // namespace pointing::estimate
