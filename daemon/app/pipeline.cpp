#include "daemon/app/pipeline.hpp"

#include <cmath>
#include <cstring>

#include "daemon/common/angles.hpp"
#include "daemon/common/mono_clock.hpp"
#include "daemon/estimate/estimator_factory.hpp"
#include "daemon/telemetry/logger.hpp"

namespace pointing::app {

namespace {
// Gyro-bias capture gives up after this long without a still window (a reboot on a swinging
// gondola): the filter's bias states converge on their own in flight. The gimbal is held
// still meanwhile, so this is also how long such a start waits before it points.
constexpr std::int64_t kBiasCaptureGiveUpNs = 15'000'000'000;

float deg(double rad) { return static_cast<float>(rad * kRadToDeg); }

void copy_text(char* dst, std::size_t n, const char* src) {
  const std::size_t len = std::min(std::strlen(src), n - 1);
  std::memcpy(dst, src, len);
  std::memset(dst + len, 0, n - len);
}
}  // namespace

Pipeline::Pipeline(PipelineQueues& queues, const config::DaemonConfig& config,
                   const Seqlock<SkySnapshot>* sky, telemetry::TelemetryLogger* logger,
                   CalibrationQueues* calibration)
    : q_(queues),
      paper_(config.daemon.algorithms != config::Algorithms::ours),
      paper_as_coded_(config.daemon.algorithms == config::Algorithms::paper_as_coded),
      controller_([&] {
        auto c = config.control;
        c.baseline = !paper_           ? control::Baseline::ours
                     : paper_as_coded_ ? control::Baseline::paper_as_coded
                                       : control::Baseline::paper;
        c.loop_rate_hz = config.daemon.loop_rate_hz;
        c.paper_loop_rate_hz = config.daemon.paper_loop_rate_hz;
        return c;
      }()),
      sky_source_(sky),
      logger_(logger),
      calibration_(calibration) {
  auto paper_cfg = config.estimate.paper;
  paper_cfg.declination_rad = config.sky.paper_declination_deg / kRadToDeg;
  paper_cfg.loop_rate_hz = paper_as_coded_ ? 0.0 : config.daemon.paper_loop_rate_hz;
  if (paper_as_coded_) paper_cfg.mag_calibration = {};  // as coded, the paper side took none
  estimator_ =
      estimate::make_estimator(paper_ ? estimate::EstimatorKind::paper : estimate::EstimatorKind::ours,
                               config.estimate.ours, paper_cfg);
  q_imu_chip_to_elev_ = paper_ ? paper_cfg.q_imu_chip_to_elev : config.estimate.ours.q_imu_chip_to_elev;
  // The paper's baseline has no thermal model: it flies the calibration's offsets as they are.
  if (!paper_) thermal_ = config.estimate.ours.accel_correction.thermal;
  if (!paper_ && config.estimate.startup_gyro_capture) {
    estimate::GyroBiasCaptureConfig bc;
    bc.q_imu_chip_to_elev = q_imu_chip_to_elev_;
    bc.accel_correction = config.estimate.ours.accel_correction;
    bias_capture_ = std::make_unique<estimate::GyroBiasCapture>(bc);
    bias_capture_active_ = true;
  }
  controller_.reset(config.control.stow_el_rad);
  el_joint_est_rad_ = config.control.stow_el_rad;
  gps_fix_latency_ns_ = static_cast<std::int64_t>(std::llround(config.devices.gps.fix_latency_s * 1e9));
}

Pipeline::~Pipeline() = default;

telemetry::UtcSource Pipeline::utc_source() const noexcept {
  if (!have_sky_) return telemetry::UtcSource::none;
  return sky_.utc_source == sky::UtcSource::system_clock_fallback ? telemetry::UtcSource::system_clock
                                                                  : telemetry::UtcSource::gps;
}

std::int64_t Pipeline::utc_now(std::int64_t t_mono_ns) const noexcept {
  return have_sky_ ? sky_.utc_at(t_mono_ns) : 0;
}

void Pipeline::refresh_sky() noexcept {
  if (!sky_source_) return;
  const std::uint64_t v = sky_source_->version();
  if (v == sky_version_) return;
  SkySnapshot s;
  if (sky_source_->load(s)) {
    sky_ = s;
    have_sky_ = true;
    sky_version_ = v;
    if (!paper_ && sky_.declination_valid) {
      estimator_->set_declination_rad(sky_.declination_rad);
      estimator_->set_inclination_rad(sky_.inclination_deg / kRadToDeg);
    }
    // The paper programmed one declination for its flight's place and date: the WMM's at the first
    // snapshot with a GPS time (the launch pad), held for the flight. As coded: its 2016 constant.
    if (paper_ && !paper_as_coded_ && !paper_declination_set_ && sky_.declination_valid &&
        sky_.utc_source != sky::UtcSource::system_clock_fallback) {
      estimator_->set_declination_rad(sky_.declination_rad);
      paper_declination_set_ = true;
    }
  }
}

void Pipeline::drain_commands() noexcept {
  OperatorCommand cmd;
  while (q_.commands.pop(cmd)) {
    ++snap_.operator_commands;
    switch (cmd.kind) {
      case OperatorCommandKind::stow:
        pending_command_.stow = true;
        break;
      case OperatorCommandKind::hold:
        hold_requested_ = true;
        break;
      case OperatorCommandKind::resume:
        hold_requested_ = false;
        pending_command_.stow = false;
        pending_command_.clear_fault = true;
        break;
      case OperatorCommandKind::calibrate_magnetometer:
        pending_command_.calibrate = control::CalibrationKind::mag_spin;
        mag_cal_requested_ = calibration_ != nullptr;
        break;
      case OperatorCommandKind::set_pointing_model:
        pointing_model_ = cmd.pointing_model;
        break;
      case OperatorCommandKind::new_target:
        pending_command_.stow = false;  // the sky service carries the new target
        break;
    }
  }
}

void Pipeline::drain_star_camera(telemetry::UtcStamp stamp) noexcept {
  // After the IMU samples of this tick: the estimator's increment ring reaches the newest sample, so
  // a solution exposed just before it can be placed.
  estimate::StarAttitude solution;
  while (q_.star_camera.pop(solution)) {
    if (paper_) continue;
    const estimate::StarUpdate update = estimator_->aid_star_camera(solution);
    if (!logger_) continue;
    const double residual_rad = estimator_->estimate().star_camera.last_residual_rad;
    logger_->log(telemetry::make_event_record(
        solution.t_exposure_mono_ns, stamp, telemetry::EventCode::star_solution, telemetry::Severity::info,
        std::llround(residual_rad * kRadToDeg / kArcsecToDeg * 1e3), estimate::to_string(update)));
  }
}

void Pipeline::drain_samples(std::int64_t utc_offset_ns) noexcept {
  const telemetry::UtcSource source = utc_source();
  auto stamp = [&](std::int64_t t) { return telemetry::UtcStamp{have_sky_ ? t + utc_offset_ns : 0, source}; };

  GpsFix fix;
  while (q_.gps.pop(fix)) {
    ++snap_.gps_fixes;
    if (!paper_ && fix.velocity_valid) {
      // The receiver's velocity, as north/east components at its solution's time: the
      // estimator's GPS velocity aiding (daemon/estimate/README.md) reads the tilt through it.
      const double track_rad = fix.track_deg / kRadToDeg;
      estimator_->aid_gps_velocity(fix.t_mono_ns - gps_fix_latency_ns_, fix.speed_mps * std::cos(track_rad),
                                   fix.speed_mps * std::sin(track_rad));
    }
    if (logger_) logger_->log(telemetry::make_gps_record(fix, stamp(fix.t_mono_ns)));
  }
  AzServoState az;
  while (q_.az_state.pop(az)) {
    ++snap_.servo_states;
    az_state_ = az;
    have_az_state_ = true;
    if (logger_) logger_->log(telemetry::make_servo_record(az, stamp(az.t_mono_ns)));
  }
  ImuSample raw;
  while (q_.imu.pop(raw)) {
    // Everything downstream (estimator, start-up capture, rate feed-forward) sees the sample as read
    // at the calibration's temperature; telemetry keeps what the chip read.
    const ImuSample imu = thermal_.corrected(raw);
    ++snap_.imu_samples;
    if (have_az_state_) estimator_->set_gimbal_joints(az_state_.joint_rad, el_joint_est_rad_);
    estimator_->update_imu(imu);
    last_imu_ = imu;
    have_imu_ = true;
    newest_sample_ns_ = std::max(newest_sample_ns_, imu.t_mono_ns);
    if (bias_capture_active_) {
      if (bias_capture_->add_imu(imu) == estimate::CaptureStatus::done) {
        if (auto b = bias_capture_->result()) {
          estimator_->set_gyro_bias(b->bias_rps, b->sigma_rps);
          snap_.gyro_bias_captured = true;
        }
        bias_capture_active_ = false;
        gyro_capture_ended_ = true;
      }
    }
    if (logger_) logger_->log(telemetry::make_imu_record(raw, stamp(raw.t_mono_ns)));
  }
  MagSample mag;
  while (q_.mag.pop(mag)) {
    ++snap_.mag_samples;
    if (mag.sensor == MagSensor::hmc5883l) {
      // During the calibration turn the field is still read through the old calibration: it would
      // pull the heading (and, through it, the vertical gyro-bias state) around with the turn. The
      // gyro alone carries the heading through the turn; the new calibration re-seeds it after.
      const bool calibrating_mag = mag_cal_requested_ && mag_spin_running();
      if (!calibrating_mag) estimator_->update_mag(mag, el_joint_est_rad_);
      if (bias_capture_active_) bias_capture_->add_mag(mag);
      if (mag_cal_requested_ && mag_spin_running() && have_az_state_) {
        calibration_->points.push(MagCalPoint{mag, az_state_.joint_rad});
      }
    }
    newest_sample_ns_ = std::max(newest_sample_ns_, mag.t_mono_ns);
    if (logger_) logger_->log(telemetry::make_mag_record(mag, stamp(mag.t_mono_ns)));
  }
  drain_star_camera(stamp(newest_sample_ns_));
  IoEvent ev;
  while (q_.events.pop(ev)) {
    if (logger_) {
      logger_->log(
          telemetry::make_event_record(ev.t_mono_ns, stamp(ev.t_mono_ns), ev.code, ev.severity, ev.value,
                                       std::string_view(ev.text, strnlen(ev.text, sizeof(ev.text)))));
    }
  }
}

std::int64_t Pipeline::tick(const TickInfo& info) noexcept {
  if (snap_.start_mono_ns == 0) snap_.start_mono_ns = info.t_wake_ns;
  snap_.t_mono_ns = info.t_wake_ns;
  snap_.tick = info.tick;
  refresh_sky();
  const std::int64_t utc_ns = utc_now(info.t_wake_ns);
  drain_commands();
  drain_calibrations();
  drain_samples(utc_ns - info.t_wake_ns);
  if (bias_capture_active_ && info.t_wake_ns - snap_.start_mono_ns > kBiasCaptureGiveUpNs) {
    bias_capture_active_ = false;  // no still window (or no IMU) in time
    gyro_capture_ended_ = true;
  }

  const estimate::AttitudeEstimate est = estimator_->estimate();
  const TargetNow target = target_now(utc_ns);
  const control::ControlInputs in = control_inputs(info, est, target);
  const control::ControlOutputs out = controller_.step(in);
  after_step(info, out, utc_ns);
  const std::int64_t latency_ns = send(out);
  publish_snapshot(est, in, out, target, utc_ns);
  log_tick(info, est, out, latency_ns, utc_ns);
  return latency_ns;
}

void Pipeline::drain_calibrations() noexcept {
  if (!calibration_) return;
  MagCalibrationPod result;
  while (calibration_->results.pop(result)) {
    if (result.valid && !paper_as_coded_) estimator_->set_mag_calibration(from_pod(result));
    pending_command_.calibration_done = true;  // the spin ends either way
    mag_cal_requested_ = false;
  }
  AccelCorrectionPod accel;
  while (calibration_->accel_results.pop(accel)) {
    const estimate::AccelCorrection correction = from_pod(accel);
    estimator_->set_accel_correction(correction);
    if (!paper_) thermal_ = correction.thermal;
  }
}

Pipeline::TargetNow Pipeline::target_now(std::int64_t utc_ns) noexcept {
  TargetNow t;
  if (!have_sky_ || !sky_.target_valid) return t;
  if (auto p = sky_.tracker.propagate(utc_ns)) {
    t.place = *p;
    t.ok = true;
  }
  return t;
}

control::ControlInputs Pipeline::control_inputs(const TickInfo& info, const estimate::AttitudeEstimate& est,
                                                const TargetNow& target) const noexcept {
  control::ControlInputs in;
  in.t_mono_ns = info.t_wake_ns;
  in.attitude.valid =
      est.initialised && have_imu_ && info.t_wake_ns - last_imu_.t_mono_ns < imu_stale_after_ns_;
  // The sky alignment (the operator's syncs) turns the estimate about the local vertical and the
  // boresight within the elevation frame.
  in.attitude.q_elev_to_ned = control::apply(pointing_model_, est.q_elev_to_ned);
  in.attitude.t_mono_ns = est.t_mono_ns;
  if (have_imu_) {
    const Eigen::Vector3d gyro(last_imu_.gyro_rps[0], last_imu_.gyro_rps[1], last_imu_.gyro_rps[2]);
    in.attitude.gyro_elev_rps = q_imu_chip_to_elev_ * gyro - est.gyro_bias_rps;
  }
  in.az_servo = az_state_;
  in.az_servo_ok = have_az_state_ && info.t_wake_ns - az_state_.t_mono_ns < az_state_stale_after_ns_;
  const sky::ObservedPlace& place = target.place;
  in.target.valid = target.ok;
  in.target.azel = {place.az_deg * kDegToRad, place.el_deg * kDegToRad};
  in.target.sky_rates_rps = {place.az_rate_dps * kDegToRad, place.el_rate_dps * kDegToRad};
  in.command = pending_command_;
  // The start-up gyro capture holds the gimbal still (mode "calibrating", kind gyro_still) until it
  // has its still window or gives up: a slewing gimbal is never still, so pointing first would make
  // the capture fail on every start.
  if (bias_capture_active_ && in.command.calibrate == control::CalibrationKind::none &&
      controller_.mode() != control::Mode::calibrating) {
    in.command.calibrate = control::CalibrationKind::gyro_still;
  }
  if (gyro_capture_ended_ && controller_.mode() == control::Mode::calibrating &&
      controller_.calibration() == control::CalibrationKind::gyro_still) {
    in.command.calibration_done = true;
  }
  in.command.stow = pending_command_.stow || (have_sky_ && sky_.stow);
  in.command.sensor_fault = hold_requested_;  // an operator hold freezes the joints like a fault hold
  return in;
}

void Pipeline::after_step(const TickInfo& info, const control::ControlOutputs& out,
                          std::int64_t utc_ns) noexcept {
  gyro_capture_ended_ = false;
  // A calibration request waits (bounded) until the mode machine takes it: one sent during the
  // start-up gyro capture or before an attitude exists must not be lost.
  if (pending_command_.calibrate == control::CalibrationKind::none ||
      (out.mode == control::Mode::calibrating && controller_.calibration() == pending_command_.calibrate) ||
      ++calibrate_wait_ticks_ > kCalibrateWaitTicks) {
    pending_command_.calibrate = control::CalibrationKind::none;
    calibrate_wait_ticks_ = 0;
  }
  pending_command_.clear_fault = false;
  pending_command_.calibration_done = false;
  el_joint_est_rad_ = out.el_joint_est_rad;
  if (logger_ && out.mode != last_mode_) {
    logger_->log(telemetry::make_event_record(
        info.t_wake_ns, telemetry::UtcStamp{utc_ns, utc_source()}, telemetry::EventCode::state_change,
        telemetry::Severity::info, static_cast<std::int64_t>(out.mode), control::to_string(out.mode)));
  }
  last_mode_ = out.mode;
}

std::int64_t Pipeline::send(const control::ControlOutputs& out) noexcept {
  control::ControlOutputs sent = out;
  sent.az.t_mono_ns = mono_now_ns();
  sent.el.t_mono_ns = sent.az.t_mono_ns;
  q_.az_commands.push(sent.az);
  q_.el_commands.push(sent.el);
  // From the newest sensor sample this tick used to the command leaving: the loop's latency.
  return newest_sample_ns_ > 0 ? sent.az.t_mono_ns - newest_sample_ns_ : 0;
}

void Pipeline::publish_snapshot(const estimate::AttitudeEstimate& est, const control::ControlInputs& in,
                                const control::ControlOutputs& out, const TargetNow& target,
                                std::int64_t utc_ns) noexcept {
  copy_text(snap_.state, sizeof(snap_.state), control::to_string(out.mode));
  snapshot_attitude(est, in);
  copy_text(snap_.target_name, sizeof(snap_.target_name), have_sky_ ? sky_.target_name : "");
  const sky::ObservedPlace& place = target.place;
  snap_.target_az_deg = target.ok ? place.az_deg : kNotProduced;
  snap_.target_el_deg = target.ok ? place.el_deg : kNotProduced;
  snap_.target_az_rate_dps = target.ok ? place.az_rate_dps : kNotProduced;
  snap_.target_el_rate_dps = target.ok ? place.el_rate_dps : kNotProduced;
  snap_.error_deg = (target.ok && in.attitude.valid) ? out.pointing_error_rad * kRadToDeg : kNotProduced;
  snap_.az_joint_deg = have_az_state_ ? az_state_.joint_rad * kRadToDeg : kNotProduced;
  snap_.el_joint_deg = out.el_joint_est_rad * kRadToDeg;
  snap_.az_command_rate_dps = out.az.joint_rate_rps * kRadToDeg;
  snap_.el_command_deg = out.el.joint_deg;
  snap_.utc_ns = utc_ns;
  snap_.bias_capture_active = bias_capture_active_;
  published_.store(snap_);
}

void Pipeline::snapshot_attitude(const estimate::AttitudeEstimate& est,
                                 const control::ControlInputs& in) noexcept {
  // The boresight through the alignment: the estimator's az/el moved by what the model changes.
  const control::AzEl raw_dir = control::azel_of(est.q_elev_to_ned * Eigen::Vector3d::UnitX());
  const control::AzEl aligned_dir = control::azel_of(in.attitude.q_elev_to_ned * Eigen::Vector3d::UnitX());
  snap_.boresight_az_deg =
      in.attitude.valid
          ? wrap_360_deg((est.boresight_az_rad + wrap_pi(aligned_dir.az_rad - raw_dir.az_rad)) * kRadToDeg)
          : kNotProduced;
  snap_.boresight_el_deg = in.attitude.valid
                               ? (est.boresight_el_rad + aligned_dir.el_rad - raw_dir.el_rad) * kRadToDeg
                               : kNotProduced;
  snap_.heading_sync_offset_deg = pointing_model_.az_offset_rad * kRadToDeg;
  snap_.raw_attitude_valid = in.attitude.valid;
  snap_.q_raw_elev_to_ned_wxyz[0] = est.q_elev_to_ned.w();
  snap_.q_raw_elev_to_ned_wxyz[1] = est.q_elev_to_ned.x();
  snap_.q_raw_elev_to_ned_wxyz[2] = est.q_elev_to_ned.y();
  snap_.q_raw_elev_to_ned_wxyz[3] = est.q_elev_to_ned.z();
  snap_.sigma_heading_deg =
      std::isfinite(est.sigma_heading_rad) ? est.sigma_heading_rad * kRadToDeg : kNotProduced;
  snap_.sigma_tilt_deg = std::isfinite(est.sigma_tilt_rad) ? est.sigma_tilt_rad * kRadToDeg : kNotProduced;
  snap_.heading_valid = est.heading_valid;
  snap_.accel_rejected = est.accel_rejected_count;
  snap_.mag_rejected = est.mag_rejected_count;
  snap_.declination_deg = std::isfinite(est.declination_rad) ? est.declination_rad * kRadToDeg : kNotProduced;
  snap_.inclination_deg = std::isfinite(est.inclination_rad) ? est.inclination_rad * kRadToDeg : kNotProduced;
  snap_.gyro_bias_dps = est.gyro_bias_rps.norm() * kRadToDeg;
  snap_.velocity_aided = est.velocity_aided;
  snap_.velocity_north_mps = est.velocity_aided ? est.velocity_ne_mps.x() : kNotProduced;
  snap_.velocity_east_mps = est.velocity_aided ? est.velocity_ne_mps.y() : kNotProduced;
  snap_.gps_extra_latency_s = est.gps_extra_latency_s;
  snap_.at_rest = est.at_rest;
  snap_.star_applied = est.star_camera.applied;
  snap_.star_gated = est.star_camera.gated;
  snap_.star_reopened = est.star_camera.reopened;
  snap_.star_too_old = est.star_camera.too_old;
  snap_.star_last_residual_arcsec = est.star_camera.applied + est.star_camera.gated > 0
                                        ? est.star_camera.last_residual_rad * kRadToDeg / kArcsecToDeg
                                        : kNotProduced;
}

void Pipeline::log_tick(const TickInfo& info, const estimate::AttitudeEstimate& est,
                        const control::ControlOutputs& out, std::int64_t latency_ns,
                        std::int64_t utc_ns) noexcept {
  if (!logger_) return;
  telemetry::TickRecord r;
  r.t_mono_ns = info.t_wake_ns;
  r.utc_ns = utc_ns;
  r.tick = info.tick;
  r.period_ns = last_wake_ns_ ? info.t_wake_ns - last_wake_ns_ : 0;
  last_wake_ns_ = info.t_wake_ns;
  r.compute_ns = mono_now_ns() - info.t_wake_ns;
  r.latency_ns = latency_ns;
  r.att_az_deg = deg(est.boresight_az_rad);
  r.att_el_deg = deg(est.boresight_el_rad);
  r.att_az_sigma_deg = deg(est.sigma_heading_rad);
  r.att_el_sigma_deg = deg(est.sigma_tilt_rad);
  r.target_az_deg = static_cast<float>(snap_.target_az_deg);
  r.target_el_deg = static_cast<float>(snap_.target_el_deg);
  r.target_az_rate_dps = static_cast<float>(snap_.target_az_rate_dps);
  r.target_el_rate_dps = static_cast<float>(snap_.target_el_rate_dps);
  if (std::isfinite(snap_.target_az_deg)) {
    r.err_az_deg = deg(wrap_pi(snap_.target_az_deg / kRadToDeg - est.boresight_az_rad));
    r.err_el_deg = static_cast<float>(snap_.target_el_deg - est.boresight_el_rad * kRadToDeg);
  }
  r.err_total_deg = static_cast<float>(snap_.error_deg);
  r.az_cmd_rate_dps = deg(out.az.joint_rate_rps);
  r.az_cmd_deg = deg(out.az.joint_rad);
  r.el_cmd_deg = static_cast<float>(out.el.joint_deg);
  r.az_joint_deg = static_cast<float>(snap_.az_joint_deg);
  r.el_joint_deg = deg(out.el_joint_est_rad);
  r.mode = static_cast<std::uint8_t>(out.mode);
  r.state = static_cast<std::uint8_t>(out.reach);
  r.az_cmd_mode = static_cast<std::uint8_t>(out.az.mode);
  r.el_cmd_enable = out.el.enable;
  r.utc_source = static_cast<std::uint8_t>(utc_source());
  logger_->log(r);
}

}  // namespace pointing::app
