#include "daemon/estimate/mekf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "daemon/estimate/frames.hpp"

namespace pointing::estimate {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// exp of a rotation vector as a unit quaternion.
Eigen::Quaterniond quat_exp(const Eigen::Vector3d& rotvec) {
  const double angle = rotvec.norm();
  if (angle < 1e-12) {
    return Eigen::Quaterniond(1.0, 0.5 * rotvec.x(), 0.5 * rotvec.y(), 0.5 * rotvec.z()).normalized();
  }
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotvec / angle));
}

// 2nd-order DLPF: equivalent noise bandwidth 1.11 × the −3 dB bandwidth (CONTROL.md §5).
constexpr double kEnbwFactor = 1.11;

// The |B| gate's expected strength from a calibration: the field its corrected samples are scaled to
// (the WMM F for the daemon's fits), or 0 (gate off) when it does not say (EST-26).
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
}  // namespace

Mekf::Mekf(const MekfConfig& config) : config_(config), rest_(rest_config(config)) {
  const double sigma_g = config_.accel_noise_density_g_rthz * std::sqrt(kEnbwFactor * config_.accel_dlpf_hz);
  r_accel_noise_ = sigma_g * sigma_g;
  innovation_power_ = r_accel_noise_;
  fast_unexplained_power_ = r_accel_noise_;
  expected_field_ut_ = calibrated_field_ut(config_.mag_calibration);
  set_rest_norm_tolerance();
}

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
  p_.middleRows<3>(9).setZero();
  p_.middleCols<3>(9).setZero();
  const double sigma = config_.mag_direction_offset_sigma_rad;
  p_.block<3, 3>(9, 9) = Eigen::Matrix3d::Identity() * sigma * sigma;
}

void Mekf::set_gyro_bias(const Eigen::Vector3d& bias_rps, double sigma_rps) {
  bias_rps_ = bias_rps;
  bias_preset_ = true;
  bias_preset_sigma_rps_ = sigma_rps;
  preset_bias_rps_ = bias_rps;
  preset_at_ns_ = last_t_ns_;
  // The new bias comes from an independent measurement: its error is uncorrelated with the attitude
  // error. Leaving the old (prior-sized) cross-covariance beside a tiny bias variance would make P
  // indefinite and the filter diverge (seen on the bench: a 450 °/s "bias" seconds after a capture).
  p_.block<3, kStates>(3, 0).setZero();
  p_.block<kStates, 3>(0, 3).setZero();
  p_.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * sigma_rps * sigma_rps;
}

void Mekf::initialise_from_accel(const Eigen::Vector3d& up_body) {
  // At rest the specific force in the body is up_body = (sin θ, −sin φ cos θ, −cos φ cos θ) for
  // R = Rz(ψ)·Ry(θ)·Rx(φ); the heading ψ is left at 0 until the magnetometer sets it.
  const double pitch = std::atan2(up_body.x(), std::hypot(up_body.y(), up_body.z()));
  const double roll = std::atan2(-up_body.y(), -up_body.z());
  q_ = rot_y(pitch) * rot_x(roll);
  const double tilt_var = config_.initial_tilt_sigma_rad * config_.initial_tilt_sigma_rad;
  const double heading_var = std::numbers::pi * std::numbers::pi / 3.0;  // uniform over a turn
  const Eigen::Matrix3d r = q_.toRotationMatrix();
  const Eigen::Vector3d var_ned(tilt_var, tilt_var, heading_var);
  p_.setZero();
  p_.block<3, 3>(0, 0) = r.transpose() * var_ned.asDiagonal() * r;  // NED-frame prior → body error
  const double bias_sigma = bias_preset_ ? bias_preset_sigma_rps_ : config_.initial_bias_sigma_rps;
  p_.block<3, 3>(3, 3) = Eigen::Matrix3d::Identity() * bias_sigma * bias_sigma;
  const double drift_sigma = config_.gyro_bias_drift_sigma_rps2;
  p_.block<3, 3>(6, 6) = Eigen::Matrix3d::Identity() * drift_sigma * drift_sigma;
  reset_field_offset();
  park_velocity();
  rest_.reset();
}

void Mekf::apply_correction(const VecX& dx) {
  q_ = (q_ * quat_exp(dx.head<3>())).normalized();
  bias_rps_ += dx.segment<3>(3);
  drift_rps2_ += dx.segment<3>(6);
  field_offset_ += dx.segment<3>(9);
  velocity_ne_mps_ += dx.tail<2>();
}

void Mekf::propagate_covariance(const Eigen::Matrix3d& a, const Eigen::Matrix<double, 2, 3>& g, double dt_s,
                                bool gyro_integrated) {
  // Φ = [A −dt·I −½dt²·I 0 0; 0 I dt·I 0 0; 0 0 I 0 0; 0 0 0 I 0; G 0 0 0 I]. Rows first (M = Φ·P), then
  // columns (P' = M·Φᵀ): block operations instead of two full products (the filter's cost,
  // estimate_bench). The velocity rows take the attitude rows from before their own update (Euler).
  // Held at rest (EST-29), the attitude's row is the identity: A = I and no bias terms.
  const double c = 0.5 * dt_s * dt_s;
  if (velocity_tracking_) p_.middleRows<2>(12) += g * p_.middleRows<3>(0);
  if (gyro_integrated)
    p_.middleRows<3>(0) = a * p_.middleRows<3>(0) - dt_s * p_.middleRows<3>(3) - c * p_.middleRows<3>(6);
  p_.middleRows<3>(3) += dt_s * p_.middleRows<3>(6);
  if (velocity_tracking_) p_.middleCols<2>(12) += p_.middleCols<3>(0) * g.transpose();
  if (gyro_integrated)
    p_.middleCols<3>(0) =
        p_.middleCols<3>(0) * a.transpose() - dt_s * p_.middleCols<3>(3) - c * p_.middleCols<3>(6);
  p_.middleCols<3>(3) += dt_s * p_.middleCols<3>(6);
}

void Mekf::update_rest_bias(const Eigen::Vector3d& gyro_mean_rps, double sigma_rps) {
  // z = ω̄ = b + n (the true rate is zero), H = [0 I 0 …].
  const Eigen::Vector3d residual = gyro_mean_rps - bias_rps_;
  const Eigen::Matrix<double, kStates, 3> pht = p_.middleCols<3>(3);
  const Eigen::Matrix3d s = p_.block<3, 3>(3, 3) + Eigen::Matrix3d::Identity() * (sigma_rps * sigma_rps);
  Eigen::Matrix<double, kStates, 3> k = pht * s.inverse();
  hold_bias_rows<3>(k);
  apply_correction(k * residual);
  joseph_update<3>(k, pht, s);
}

void Mekf::undo_rest() {
  // A steady turn slower than the bias was known reads as a bias: learned, it would be confidently
  // wrong, and the heading would run off at that rate after the rest. The value from before the rest
  // is an independent one (uncorrelated with what the rest did to the attitude), walked since.
  const double walk = config_.gyro_bias_walk_rps_rts;
  const double elapsed_s = std::max(0.0, 1e-9 * static_cast<double>(last_t_ns_ - rest_entry_ns_));
  bias_rps_ = rest_entry_bias_rps_;
  p_.middleRows<3>(3).setZero();
  p_.middleCols<3>(3).setZero();
  p_.block<3, 3>(3, 3) = rest_entry_bias_cov_ + Eigen::Matrix3d::Identity() * walk * walk * elapsed_s;
  // The attitude held while that motion went on: open it by what the reference tests may have missed.
  const RestDetectorConfig& rc = rest_.config();
  const Eigen::Matrix3d r = q_.toRotationMatrix();
  const Eigen::Vector3d var_ned(rc.missed_tilt_rad * rc.missed_tilt_rad,
                                rc.missed_tilt_rad * rc.missed_tilt_rad,
                                rc.missed_turn_rad * rc.missed_turn_rad);
  p_.block<3, 3>(0, 0) += r.transpose() * var_ned.asDiagonal() * r;
}

template <int M>
void Mekf::hold_bias_rows(Eigen::Matrix<double, kStates, M>& k) const {
  if (last_t_ns_ < bias_hold_until_ns_) k.template middleRows<9>(3).setZero();
}

template <int M>
void Mekf::joseph_update(const Eigen::Matrix<double, kStates, M>& k,
                         const Eigen::Matrix<double, kStates, M>& pht, const Eigen::Matrix<double, M, M>& s) {
  // Joseph form (I − K·H)·P·(I − K·H)ᵀ + K·R·Kᵀ, expanded with U = P·Hᵀ and S = H·P·Hᵀ + R:
  // P − K·Uᵀ − U·Kᵀ + K·S·Kᵀ. Exact for any gain (the magnetometer's is projected, not optimal).
  const Eigen::Matrix<double, kStates, M> ks = k * s;
  p_ += ks * k.transpose() - k * pht.transpose() - pht * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
}

void Mekf::set_accel_correction(const AccelCorrection& correction) {
  // Bound on the gravity direction's move: the offset change over 1 g plus the largest gain change.
  const double shift_rad =
      (correction.offset_mps2 - config_.accel_correction.offset_mps2).norm() / config_.gravity_mps2 +
      (correction.gain - config_.accel_correction.gain).cwiseAbs().maxCoeff();
  config_.accel_correction = correction;
  set_rest_norm_tolerance();
  if (initialised_) {
    p_.block<3, 3>(0, 0) += Eigen::Matrix3d::Identity() * shift_rad * shift_rad;
    // The bias states were learned against the old gravity reference: a payload turned through poses
    // (the six-position procedure itself) saw its offsets as a moving tilt, which the bias states
    // partly absorbed.
    if (bias_preset_) {
      // A still capture (or the persisted value) is an independent measurement that never saw the
      // accelerometer: go back to it, with the bias's random walk since then on its variance. (The
      // first fix, below, re-opened the tilt axes to 0.7 °/s for a 70 mg offset; that turned the
      // bias hold off — it needs a bias known better than the scale error could corrupt it — so the
      // slews after the procedure taught it their scale error: 0.4 °/s, held through the
      // magnetometer spin, and 0.05–0.15° in the first 10 s of the bench's float, EST-21.)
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
      // about the vertical: only the magnetometer observes it, and widened (first version) the heading
      // wandered 0.4° on the bench for tens of seconds.
      const double bias_sigma = shift_rad * config_.min_tilt_natural_freq_rps;
      const Eigen::Vector3d down_body = q_.conjugate() * Eigen::Vector3d::UnitZ();
      p_.block<3, 3>(3, 3) +=
          (Eigen::Matrix3d::Identity() - down_body * down_body.transpose()) * bias_sigma * bias_sigma;
    }
    // The drift states took in the same errors, and a "ramp" learned over half a minute of poses means
    // nothing: back to their prior (zero, uncorrelated).
    drift_rps2_.setZero();
    p_.middleRows<3>(6).setZero();
    p_.middleCols<3>(6).setZero();
    p_.block<3, 3>(6, 6) =
        Eigen::Matrix3d::Identity() * config_.gyro_bias_drift_sigma_rps2 * config_.gyro_bias_drift_sigma_rps2;
    // The innovation power averaged so far measured the old reference's errors, not sway: start over.
    innovation_power_ = r_accel_noise_;
    fast_unexplained_power_ = r_accel_noise_;
    accel_updates_ = 0;
  }
}

ImuUpdate Mekf::update_imu(const ImuSample& sample) {
  const Eigen::Vector3d accel =
      config_.q_imu_chip_to_elev * config_.accel_correction.apply(to_eigen(sample.accel_mps2));
  const Eigen::Vector3d gyro = config_.q_imu_chip_to_elev * to_eigen(sample.gyro_rps);
  temp_c_ = sample.temp_c;
  const double accel_norm = accel.norm();
  // An uncalibrated chip reads up to 11 % off 1 g at rest: its gate is that much wider (or the filter
  // would never see gravity before the six-position calibration).
  const double gate =
      config_.accel_norm_gate + (config_.accel_correction.calibrated ? 0.0 : kUncalibratedAccelNormError);
  const bool accel_ok = accel_norm > 0.0 && std::abs(accel_norm / config_.gravity_mps2 - 1.0) <= gate;

  if (!initialised_) {
    last_t_ns_ = sample.t_mono_ns;
    if (!accel_ok) {
      return ImuUpdate::accel_rejected;  // wait for a usable gravity reference
    }
    initialise_from_accel(accel / accel_norm);
    initialised_ = true;
    return ImuUpdate::initialised;
  }

  const double dt_s = sample_step_s(last_t_ns_, sample.t_mono_ns, config_.max_dt_s);
  if (dt_s == 0.0) {
    return ImuUpdate::bad_dt;
  }

  // --- At rest? (EST-29, rest_detector.hpp.) When a rest ends, one its reference tests ended is undone
  // (undo_rest), and the last samples held as rest (a motion's first, perhaps) turn the attitude now.
  const double q_angle = config_.gyro_noise_density_rps_rthz * config_.gyro_noise_density_rps_rthz * dt_s;
  RestStep rest{};
  if (config_.rest_detection) {
    const double bias_sigma_rps = std::sqrt(std::max(0.0, p_.diagonal().segment<3>(3).maxCoeff()));
    rest = rest_.update(gyro, bias_rps_, bias_sigma_rps, accel / config_.gravity_mps2, az_joint_rad_,
                        el_joint_rad_, dt_s);
    if (rest.event == RestEvent::left && rest.by_reference_test) undo_rest();
    if (rest.event == RestEvent::left && rest.skipped_samples > 0) {
      q_ = (q_ * quat_exp(rest.skipped_rate_sum_rps * dt_s)).normalized();
      p_.diagonal().head<3>().array() += q_angle * rest.skipped_samples;
    }
  }
  const bool at_rest = rest_.at_rest();

  // --- Propagation. δθ̇ = −[ω×]δθ − δb − n_g, δḃ = n_b (body-frame error, q_true = q ⊗ δq). At rest
  // the true rate is zero and the attitude is held: δθ̇ = n_rest.
  const Eigen::Vector3d omega = at_rest ? Eigen::Vector3d::Zero() : Eigen::Vector3d(gyro - bias_rps_);
  const Eigen::Quaterniond dq = quat_exp(omega * dt_s);
  q_ = (q_ * dq).normalized();
  bias_rps_ += drift_rps2_ * dt_s;
  // Velocity (GPS aiding, header): v̇ = R·f + g, so δv̇ = −R̂·[f×]·δθ (f_true = R̂(I + [δθ×])·f).
  // The accelerometer's |a| gate does not apply: an INS uses every specific force.
  Eigen::Matrix<double, 2, 3> g_velocity = Eigen::Matrix<double, 2, 3>::Zero();
  if (velocity_tracking_) {
    const Eigen::Matrix3d r_hat = q_.toRotationMatrix();
    const Eigen::Vector3d f_ned = r_hat * accel;
    velocity_ne_mps_ += dt_s * f_ned.head<2>();  // gravity has no horizontal part
    propagated_ne_mps_ += dt_s * f_ned.head<2>();
    g_velocity = -dt_s * (r_hat * skew(accel)).topRows<2>();
    record_velocity(sample.t_mono_ns);
  }
  // δθ' = R(dq)ᵀ·δθ − dt·δb − ½dt²·δḃ, δb' = δb + dt·δḃ, δḃ' = δḃ, δv' = δv + G·δθ: P' = Φ·P·Φᵀ, by blocks.
  propagate_covariance(dq.toRotationMatrix().transpose(), g_velocity, dt_s, !at_rest);
  const double rest_noise = config_.rest_rate_noise_rps_rthz;
  const double q_bias = config_.gyro_bias_walk_rps_rts * config_.gyro_bias_walk_rps_rts * dt_s;
  const double q_drift = config_.gyro_bias_drift_walk_rps2_rts * config_.gyro_bias_drift_walk_rps2_rts * dt_s;
  p_.diagonal().head<3>().array() += at_rest ? rest_noise * rest_noise * dt_s : q_angle;
  p_.diagonal().segment<3>(3).array() += q_bias;
  p_.diagonal().segment<3>(6).array() += q_drift;
  // The field direction's offset (EST-25): a slow walk, and a new calibration error once the frame
  // has turned far enough round that the field crosses the chip elsewhere.
  const double walk = config_.mag_direction_offset_walk_rps_rts;
  p_.diagonal().segment<3>(9).array() += walk * walk * dt_s;
  if (velocity_tracking_) {
    const double q_v = config_.velocity_walk_mps2_rthz * config_.velocity_walk_mps2_rthz * dt_s;
    p_.diagonal().tail<2>().array() += q_v;
    // A receiver silent for long (above 18 km, SiRF StarIII) leaves nothing to aid: park the states.
    if (sample.t_mono_ns - last_velocity_fix_ns_ >
        static_cast<std::int64_t>(config_.gps_velocity_timeout_s * 1e9))
      park_velocity();
  }
  const Eigen::Vector3d elevation_axis_ned = q_ * Eigen::Vector3d::UnitY();
  const double axis_heading_rad = std::atan2(elevation_axis_ned.y(), elevation_axis_ned.x());
  if (std::abs(wrap_pi(axis_heading_rad - field_offset_heading_rad_)) >
      config_.mag_direction_offset_turn_rad) {
    reset_field_offset_variance();
    field_offset_heading_rad_ = axis_heading_rad;
  }
  // Scale-factor uncertainty of a fast turn. A scale error is systematic: after turning Φ about a body
  // axis the attitude is off by up to σ_s·Φ, so the variance grows as (σ_s·Φ)², not linearly as white
  // noise would (the first version, white above 20 °/s, added nothing in the 20 °/s magnetometer spin
  // and its tilt error came out over ~10 s at the tilt loop's pace). Φ counts over the bias hold
  // just below: from the turn's start to 2 s after its end. Below the hold rate (the sway: 1.35/3.87 °/s RMS,
  // CONTROL.md §4) nothing is added, or the sway would come in through the accelerometer. Φ is the net
  // (signed) turn per body axis, and the variance follows its largest excursion: turning back undoes a
  // scale error, so a servo's jitter as it settles after the turn adds nothing. (Counted as ∫|ω|, the
  // bench's jitter after the magnetometer spin kept the heading's σ at 0.06–0.07° for the 2 s hold,
  // and the first camera frame took it: EST-22.)
  const double rate = omega.norm();
  // Only a bias known better than the scale error could corrupt it is held (a start on an unknown
  // bias, up to 20 °/s, reads as a fast turn and must still learn it).
  const double bias_sigma_max = std::sqrt(std::max(0.0, p_.diagonal().segment<3>(3).maxCoeff()));
  if (rate > config_.gyro_bias_hold_rate_rps && config_.gyro_scale_sigma * rate > 3.0 * bias_sigma_max) {
    bias_hold_until_ns_ = sample.t_mono_ns + static_cast<std::int64_t>(config_.gyro_bias_hold_s * 1e9);
  }
  if (sample.t_mono_ns < bias_hold_until_ns_) {
    turned_rad_ += omega * dt_s;
    const Eigen::Vector3d excursion = turned_rad_.cwiseAbs().cwiseMax(turn_excursion_rad_);
    const double s2 = config_.gyro_scale_sigma * config_.gyro_scale_sigma;
    p_.diagonal().head<3>() += s2 * (excursion.cwiseAbs2() - turn_excursion_rad_.cwiseAbs2());
    turn_excursion_rad_ = excursion;
  } else {
    turned_rad_.setZero();
    turn_excursion_rad_.setZero();
  }

  // --- At rest, a still span's gyro mean is the bias (EST-29).
  if (rest.event == RestEvent::entered) {
    rest_entry_bias_rps_ = bias_rps_;
    rest_entry_bias_cov_ = p_.block<3, 3>(3, 3);
    rest_entry_ns_ = sample.t_mono_ns;
  }
  if (rest.event == RestEvent::entered || rest.event == RestEvent::still_block)
    update_rest_bias(rest.gyro_mean_rps, rest.gyro_mean_sigma_rps);

  // --- Accelerometer as gravity reference.
  accel_rejected_ = !accel_ok;
  if (!accel_ok) {
    ++accel_rejected_count_;
    return ImuUpdate::accel_rejected;
  }
  const bool in_fast_turn = sample.t_mono_ns < bias_hold_until_ns_;
  const Eigen::Vector3d up_meas = accel / accel_norm;
  const Eigen::Vector3d up_pred = q_.conjugate() * Eigen::Vector3d(0.0, 0.0, -1.0);
  Eigen::Vector3d residual = up_meas - up_pred;
  // With GPS velocity (EST-28) the swing is no longer the accelerometer's error to notch out: the
  // velocity takes it as the acceleration it is. Left in, it raises R below (its power is the
  // string's, slow lean included), so a swinging payload leans on the velocity and a still one keeps
  // its gravity reference.
  if (config_.swing_freq_hz > 0.0 && !velocity_tracking_) {
    // Pendulum notch (header): band-pass the residual in the payload frame, take that part out.
    // Semi-implicit Euler: ω0·dt = 0.006 at 200 Hz, so the band-pass's peak stays within 0.1 % of 1.
    const Eigen::Matrix3d r_elev_to_base = (rot_z(az_joint_rad_) * rot_y(el_joint_rad_)).toRotationMatrix();
    const double w0 = 2.0 * std::numbers::pi * config_.swing_freq_hz;
    const double two_zeta_w0 = 2.0 * config_.swing_notch_damping * w0;
    const Eigen::Vector3d u = r_elev_to_base * residual;
    swing_v_ += dt_s * (u - two_zeta_w0 * swing_v_ - w0 * w0 * swing_x_);
    swing_x_ += dt_s * swing_v_;
    const Eigen::Vector3d band = two_zeta_w0 * swing_v_;
    // Only as much as is swing: accelerometer noise alone puts r·dt·ζ_b·ω0 per axis (two axes ⟂ up)
    // through the band-pass; a still payload then keeps its full accelerometer (no gyro-only band).
    const double alpha_band = std::min(
        1.0, std::max(dt_s / config_.accel_disturbance_avg_s, 1.0 / static_cast<double>(accel_updates_ + 1)));
    if (!in_fast_turn) band_power_ += alpha_band * (band.squaredNorm() - band_power_);
    const double noise_band_power = 2.0 * r_accel_noise_ * dt_s * 0.5 * two_zeta_w0;
    swing_weight_ =
        band_power_ > 0.0 ? std::clamp(1.0 - 2.0 * noise_band_power / band_power_, 0.0, 1.0) : 0.0;
    residual -= r_elev_to_base.transpose() * (swing_weight_ * band);
  }
  Eigen::Matrix<double, 3, kStates> h = Eigen::Matrix<double, 3, kStates>::Zero();
  h.block<3, 3>(0, 0) = skew(up_pred);  // up_true ≈ up_pred + up_pred × δθ

  // Adaptive R: the innovation power beyond what noise and the filter's own uncertainty explain is a
  // non-gravity specific force (sway); as coloured noise of correlation time τ_c it weighs like white
  // noise of variance (2·τ_c/dt)·power per sample.
  // H = [H_θ 0 0]: only the attitude block of P enters S.
  const Eigen::Matrix3d h_theta = h.leftCols<3>();
  const Eigen::Matrix3d hph = h_theta * p_.topLeftCorner<3, 3>() * h_theta.transpose();
  const double expected_power = r_accel_noise_ + 0.5 * hph.trace();
  // A running mean until the averaging time is filled, then exponential: a ramp up from zero would
  // read a swinging start as calm for the first ~20 s and let the string direction in.
  // Not in a fast turn and its hold (EST-24): its residuals are the gyro's scale error and the slew,
  // not sway. Averaged in, the magnetometer spin's residuals left R at 27× the noise for 15 s on the
  // bench (float 9001), and the tilt took the spin's 0.19° out at that slow pace, ringing.
  if (!in_fast_turn) {
    ++accel_updates_;
    const double alpha = std::min(
        1.0, std::max(dt_s / config_.accel_disturbance_avg_s, 1.0 / static_cast<double>(accel_updates_)));
    innovation_power_ += alpha * (0.5 * residual.squaredNorm() - innovation_power_);
  }
  // EST-30: a swing can begin inside a fast turn's hold (a spin as the string starts to swing; the
  // bench's release right after the launch pad's magnetometer turn), which the average above does not
  // see. So a fast average runs through turns too, of the residual power beyond what the attitude's own
  // uncertainty explains, sample by sample (the turn's scale error is in that uncertainty, EST-24's
  // worry: through the bench's launch-pad turn this sat at 0–2 % of the noise). Frozen, the bench's
  // turbulent 9003 took 0.6° of its string's first lean into the tilt in the 2 s hold after the turn,
  // at 1/40 000 of the R the swing asked for a second later.
  const double alpha_fast = std::min(1.0, dt_s / config_.accel_disturbance_attack_s);
  fast_unexplained_power_ = std::max(
      0.0, fast_unexplained_power_ +
               alpha_fast * (0.5 * (residual.squaredNorm() - hph.trace()) - fast_unexplained_power_));
  // Aided (EST-28, below), the excess is weighed 130× more heavily: the 20 s average's own noise (2 %)
  // must not read as a lean, so only power beyond twice what noise explains counts. The fast average
  // (±5 % of noise alone over its 1 s) counts only aided: unaided, the notch takes the swing.
  const double threshold = velocity_tracking_ ? 2.0 : 1.1;
  const double excess =
      std::max({0.0, innovation_power_ - threshold * expected_power,
                velocity_tracking_ ? fast_unexplained_power_ - threshold * r_accel_noise_ : 0.0});
  // With GPS velocity (EST-28) the excess is weighed as the string's slow lean, coloured over the
  // averaging time, not as sway of τ_c = 0.15 s: at 0.15 s the 200 samples a second outvoted the 1 Hz
  // velocity twentyfold in the slow band (the pendulum test: 0.38° with or without the velocity). And
  // no floor: the bias is observed through the velocity too. A still payload has no excess and keeps
  // its full gravity reference (without it, the velocity alone held the tilt to 0.1° instead of 0.01°).
  const double corr_time_s =
      velocity_tracking_ ? config_.accel_disturbance_avg_s : config_.accel_disturbance_corr_time_s;
  const double wn = config_.min_tilt_natural_freq_rps;
  const double r_accel_max =
      velocity_tracking_
          ? std::numeric_limits<double>::infinity()
          : config_.gyro_bias_walk_rps_rts * config_.gyro_bias_walk_rps_rts / (wn * wn * wn * wn * dt_s);
  // And a lean is allowed for even where the excess sees none: a pendulum that leans without swinging
  // reads "level" sample after sample, so its residual stays small while the estimate follows it (the
  // bench's tethered 9001 with its calibration loaded: the tilt ran 2.7° off at a reported σ of 0.06°,
  // and the velocity, five times refused, restarted every 9 s). Its floor is a lean of
  // `lean_accel_mps2` coloured over the averaging time.
  const double lean = velocity_tracking_ ? config_.lean_accel_mps2 / config_.gravity_mps2 : 0.0;
  const double r_lean = (2.0 * corr_time_s / dt_s) * lean * lean;
  const double r_accel = std::max(r_lean, std::min(std::max(r_accel_noise_, r_accel_max),
                                                   r_accel_noise_ + (2.0 * corr_time_s / dt_s) * excess));

  const Eigen::Matrix3d s = hph + Eigen::Matrix3d::Identity() * r_accel;
  const Eigen::Matrix<double, kStates, 3> pht = p_.leftCols<3>() * h_theta.transpose();
  Eigen::Matrix<double, kStates, 3> k = pht * s.inverse();
  hold_bias_rows<3>(k);
  apply_correction(k * residual);
  joseph_update<3>(k, pht, s);
  return ImuUpdate::ok;
}

MagUpdate Mekf::update_mag(const MagSample& sample, double el_joint_rad) {
  if (sample.overflow) {
    ++mag_rejected_count_;
    return MagUpdate::overflow;
  }
  if (!initialised_) {
    return MagUpdate::not_initialised;
  }
  const Eigen::Vector3d m_az =
      config_.q_mag_chip_to_az * config_.mag_calibration.apply(to_eigen(sample.field_ut));
  // R_elev_to_az = Ry(el_joint) (daemon/common/README.md), so m_elev = Ry(el_joint)ᵀ·m_az.
  const Eigen::Vector3d m_elev = rot_y(el_joint_rad).conjugate() * m_az;
  const double field_ut = m_elev.norm();
  if (expected_field_ut_ > 0.0 && std::abs(field_ut / expected_field_ut_ - 1.0) > config_.mag_field_gate) {
    ++mag_rejected_count_;
    return MagUpdate::field_rejected;  // a servo current or a nearby magnet, not the Earth's field
  }
  if (config_.rest_detection) rest_.add_mag(m_elev);  // a turn about the vertical ends a rest (EST-29)
  const Eigen::Vector3d m_ned = q_ * m_elev;
  const double horizontal_ut = std::hypot(m_ned.x(), m_ned.y());
  if (horizontal_ut < config_.mag_min_horizontal_ut) {
    ++mag_rejected_count_;
    return MagUpdate::field_rejected;
  }
  // Magnetic north lies at azimuth = declination; the yaw correction (about NED down) is the gap.
  const double innovation = wrap_pi(config_.declination_rad - std::atan2(m_ned.y(), m_ned.x()));
  if (!heading_valid_) {
    q_ = (rot_z(innovation) * q_).normalized();
    heading_valid_ = true;
    // The turn so far no longer counts: its heading error went with the old heading, so what this
    // turn adds from here (the slew back after the magnetometer spin) widens from zero (EST-22).
    turned_rad_.setZero();
    turn_excursion_rad_.setZero();
    // The heading now rests on this one sample: its variance is that sample's, not whatever the
    // filter believed before (else a new calibration's first, noisy sample would be held for tens of
    // seconds). Project the old heading uncertainty out (rows and columns along NED down in the body
    // frame) and put the measurement's in.
    const Eigen::Vector3d down_body = q_.conjugate() * Eigen::Vector3d::UnitZ();
    MatP t = MatP::Identity();
    t.block<3, 3>(0, 0) -= down_body * down_body.transpose();
    const double sigma_heading = config_.mag_noise_ut / horizontal_ut;
    p_ = t * p_ * t.transpose();
    p_.block<3, 3>(0, 0) += (sigma_heading * sigma_heading) * down_body * down_body.transpose();
    return MagUpdate::heading_initialised;
  }
  // Full Jacobian of the heading w.r.t. the body-frame error: m_ned ≈ m̂_ned − R̂·[m_b×]·δθ, so tilt
  // errors show up in the heading (by tan(dip)); S therefore accounts for them. The correction itself
  // is then projected onto the rotation about NED down: the magnetometer is a heading reference only
  // (a soft-iron or servo-current error must not tip the elevation). Joseph form keeps P consistent
  // for this modified gain.
  const Eigen::Matrix3d r_hat = q_.toRotationMatrix();
  const Eigen::Vector3d daz_dm(-m_ned.y() / (horizontal_ut * horizontal_ut),
                               m_ned.x() / (horizontal_ut * horizontal_ut), 0.0);
  Eigen::Matrix<double, 1, kStates> h = Eigen::Matrix<double, 1, kStates>::Zero();
  h.head<3>() = -(daz_dm.transpose() * r_hat * skew(m_elev));
  const double sigma_heading = config_.mag_noise_ut / horizontal_ut;
  const double r = sigma_heading * sigma_heading;
  const VecX pht = p_.leftCols<3>() * h.head<3>().transpose();  // h = [h_θ 0 0]
  const double s = h.head<3>().dot(pht.head<3>()) + r;
  // 5σ, but never tighter than 2°: unmodelled (sway-correlated) tilt errors must not lock it out.
  const double gate_rad =
      std::max(config_.mag_innovation_gate_sigma * std::sqrt(s), config_.mag_innovation_gate_floor_rad);
  if (std::abs(innovation) > gate_rad) {
    ++mag_rejected_count_;
    if (++mag_consecutive_rejects_ >= config_.mag_reinit_after_rejects) {
      // Persistent disagreement: re-seed the heading from the next sample and reopen its variance.
      heading_valid_ = false;
      mag_consecutive_rejects_ = 0;
      const Eigen::Vector3d down_body = r_hat.transpose() * Eigen::Vector3d::UnitZ();
      p_.block<3, 3>(0, 0) += (std::numbers::pi * std::numbers::pi / 3.0) * down_body * down_body.transpose();
    }
    return MagUpdate::innovation_rejected;
  }
  mag_consecutive_rejects_ = 0;
  VecX k = pht / s;
  const Eigen::Vector3d down_body = r_hat.transpose() * Eigen::Vector3d::UnitZ();
  k.head<3>() = down_body * down_body.dot(k.head<3>());
  // Nor does it move the velocity (EST-28): its innovation carries the tilt error (by tan(dip)), which
  // this gain does not correct; through the velocity's correlation with the tilt that part would go
  // into the velocity instead, and the GPS would then find no tilt to correct (the still pendulum
  // test: the tilt's σ stuck at 1.3° for 80 s).
  k.tail<2>().setZero();
  hold_bias_rows<1>(k);
  apply_correction(k * innovation);
  joseph_update<1>(k, pht, Eigen::Matrix<double, 1, 1>(s));
  update_field_direction(m_elev, field_ut, el_joint_rad);
  return MagUpdate::ok;
}

void Mekf::update_field_direction(const Eigen::Vector3d& m_elev, double field_ut, double el_joint_rad) {
  // An uncalibrated field is degrees off in direction (the bench's hard iron: 4 µT of 42).
  if (!config_.mag_tilt_reference || !config_.mag_calibration.valid || !inclination_valid_) return;
  const double cos_incl = std::cos(inclination_rad_);
  const Eigen::Vector3d field_dir_ned(cos_incl * std::cos(config_.declination_rad),
                                      cos_incl * std::sin(config_.declination_rad),
                                      std::sin(inclination_rad_));
  // measured = R̂ᵀ·dir + R_el→azᵀ·o: the offset lives in the azimuth frame (m_elev = Ry(el)ᵀ·m_az).
  const Eigen::Matrix3d r_az_to_elev = rot_y(el_joint_rad).conjugate().toRotationMatrix();
  const Eigen::Vector3d pred = q_.conjugate() * field_dir_ned;
  const Eigen::Vector3d residual = m_elev / field_ut - pred - r_az_to_elev * field_offset_;
  Eigen::Matrix<double, 3, kStates> h = Eigen::Matrix<double, 3, kStates>::Zero();
  h.leftCols<3>() = skew(pred);  // dir_true ≈ pred + pred × δθ, as for gravity
  h.middleCols<3>(9) = r_az_to_elev;
  const double noise = config_.mag_noise_ut / field_ut;
  const Eigen::Matrix<double, kStates, 3> pht = p_ * h.transpose();
  const Eigen::Matrix3d s = h * pht + Eigen::Matrix3d::Identity() * (noise * noise);
  // A servo current or a magnet tips the field: beyond 5σ (at least 2°) this sample is no reference.
  const double gate_rad = std::max(config_.mag_innovation_gate_sigma * std::sqrt(0.5 * s.trace()),
                                   config_.mag_direction_gate_rad);
  if (residual.norm() > gate_rad) return;
  Eigen::Matrix<double, kStates, 3> k = pht * s.inverse();
  // Tilt only: the heading update above already took the field's heading, and the heading's
  // correction stays about NED down. The Joseph form keeps P exact for this projected gain.
  const Eigen::Vector3d down_body = q_.conjugate() * Eigen::Vector3d::UnitZ();
  k.topRows<3>() =
      ((Eigen::Matrix3d::Identity() - down_body * down_body.transpose()) * k.topRows<3>()).eval();
  // Nor the velocity (EST-28), for the heading update's reason: the heading part of this innovation,
  // which the projected gain does not correct, would go into the velocity through its correlation.
  k.bottomRows<2>().setZero();
  hold_bias_rows<3>(k);
  apply_correction(k * residual);
  joseph_update<3>(k, pht, s);
}

void Mekf::park_velocity() {
  velocity_tracking_ = false;
  p_.middleRows<2>(12).setZero();
  p_.middleCols<2>(12).setZero();
  velocity_history_count_ = 0;
}

void Mekf::record_velocity(std::int64_t t_ns) {
  const std::size_t n = velocity_history_.size();
  if (velocity_history_count_ > 0) {
    const VelocityPoint& last = velocity_history_[(velocity_history_next_ + n - 1) % n];
    if (t_ns - last.t_ns < kVelocityHistoryStepNs) return;
  }
  velocity_history_[velocity_history_next_] = VelocityPoint{t_ns, propagated_ne_mps_};
  velocity_history_next_ = (velocity_history_next_ + 1) % n;
  velocity_history_count_ = std::min(velocity_history_count_ + 1, n);
}

Eigen::Vector2d Mekf::velocity_at(std::int64_t t_ns) const {
  // The best estimate of the velocity at t: the current one less what the accelerometer added since
  // (the history holds the running integral of R̂·f, which corrections never touch).
  const std::size_t n = velocity_history_.size();
  if (velocity_history_count_ == 0) return velocity_ne_mps_;
  VelocityPoint after = velocity_history_[(velocity_history_next_ + n - 1) % n];
  if (t_ns >= after.t_ns) return velocity_ne_mps_;  // within one history step of now
  for (std::size_t i = 1; i < velocity_history_count_; ++i) {
    const VelocityPoint& before = velocity_history_[(velocity_history_next_ + n - 1 - i) % n];
    if (before.t_ns <= t_ns) {
      const double u =
          static_cast<double>(t_ns - before.t_ns) / static_cast<double>(after.t_ns - before.t_ns);
      const Eigen::Vector2d then =
          before.integral_ne_mps + u * (after.integral_ne_mps - before.integral_ne_mps);
      return velocity_ne_mps_ - (propagated_ne_mps_ - then);
    }
    after = before;
  }
  return velocity_ne_mps_ - (propagated_ne_mps_ - after.integral_ne_mps);  // before the history: its start
}

VelocityUpdate Mekf::update_gps_velocity(std::int64_t t_fix_mono_ns, double north_mps, double east_mps) {
  if (!config_.gps_velocity_aiding) return VelocityUpdate::disabled;
  if (!initialised_) return VelocityUpdate::not_initialised;
  if (!std::isfinite(north_mps) || !std::isfinite(east_mps)) return VelocityUpdate::rejected;
  const Eigen::Vector2d measured(north_mps, east_mps);
  const double r = config_.gps_velocity_sigma_mps * config_.gps_velocity_sigma_mps;
  if (!velocity_tracking_) {
    // First fix (or the first after an outage): the velocity starts at the receiver's, uncorrelated.
    velocity_tracking_ = true;
    velocity_ne_mps_ = measured;
    p_.middleRows<2>(12).setZero();
    p_.middleCols<2>(12).setZero();
    p_.block<2, 2>(12, 12) = Eigen::Matrix2d::Identity() * r;
    velocity_history_count_ = 0;
    last_velocity_fix_ns_ = t_fix_mono_ns;
    velocity_rejects_ = 0;
    return VelocityUpdate::initialised;
  }
  const Eigen::Vector2d residual = measured - velocity_at(t_fix_mono_ns);
  const Eigen::Matrix2d s = p_.block<2, 2>(12, 12) + Eigen::Matrix2d::Identity() * r;
  const double gate = config_.gps_velocity_gate_sigma;
  if (residual.dot(s.ldlt().solve(residual)) > gate * gate &&
      residual.norm() > config_.gps_velocity_gate_floor_mps) {
    // A receiver glitch, or (if it persists) a velocity that has run off because the tilt did: start
    // the velocity over and reopen the tilt by a degree, so the fixes after pull it back.
    if (++velocity_rejects_ >= config_.gps_velocity_reinit_after_rejects) {
      park_velocity();
      const Eigen::Vector3d down_body = q_.conjugate() * Eigen::Vector3d::UnitZ();
      const double reopen = config_.gps_velocity_restart_tilt_sigma_rad;
      p_.block<3, 3>(0, 0) +=
          (Eigen::Matrix3d::Identity() - down_body * down_body.transpose()) * reopen * reopen;
    }
    return VelocityUpdate::rejected;
  }
  velocity_rejects_ = 0;
  last_velocity_fix_ns_ = t_fix_mono_ns;
  const Eigen::Matrix<double, kStates, 2> pht = p_.middleCols<2>(12);  // H = [0 … 0 I₂]
  Eigen::Matrix<double, kStates, 2> k = pht * s.inverse();
  hold_bias_rows<2>(k);
  apply_correction(k * residual);
  joseph_update<2>(k, pht, s);
  return VelocityUpdate::ok;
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
  e.gyro_bias_sigma_rps = std::sqrt(std::max(0.0, p_.diagonal().segment<3>(3).mean()));
  e.temp_c = temp_c_;
  const Eigen::Matrix3d r = q_.toRotationMatrix();
  const Eigen::Matrix3d p_ned = r * p_.block<3, 3>(0, 0) * r.transpose();
  e.sigma_tilt_rad = std::sqrt(std::max(0.0, 0.5 * (p_ned(0, 0) + p_ned(1, 1))));
  e.sigma_heading_rad = std::sqrt(std::max(0.0, p_ned(2, 2)));
  e.initialised = initialised_;
  e.heading_valid = heading_valid_;
  e.accel_rejected = accel_rejected_;
  e.accel_rejected_count = accel_rejected_count_;
  e.mag_rejected_count = mag_rejected_count_;
  e.accel_disturbance_rad = std::sqrt(std::max(0.0, innovation_power_));
  e.velocity_aided = velocity_tracking_;
  e.velocity_ne_mps = velocity_ne_mps_;
  e.at_rest = rest_.at_rest();
  e.declination_rad = config_.declination_rad;
  e.inclination_rad = inclination_valid_ && config_.mag_tilt_reference
                          ? inclination_rad_
                          : std::numeric_limits<double>::quiet_NaN();
  return e;
}

}  // namespace pointing::estimate
