#pragma once
// The RT loop's work each tick (daemon/app/README.md): drain the inbox (samples, operator
// commands), estimate the attitude, propagate the target from the sky snapshot, run the
// controller, hand the commands to the outbox, log the tick, publish the status snapshot.
// Real-time safe: no allocation, no locks, no logging, no system calls (clock reads aside).
#include <memory>

#include "daemon/app/calibration_service.hpp"
#include "daemon/app/operator_command.hpp"
#include "daemon/app/pipeline_snapshot.hpp"
#include "daemon/app/rt_loop.hpp"
#include "daemon/app/sky_snapshot.hpp"
#include "daemon/common/seqlock.hpp"
#include "daemon/common/spsc_queue.hpp"
#include "daemon/config/daemon_config.hpp"
#include "daemon/control/pointing_controller.hpp"
#include "daemon/control/pointing_model.hpp"
#include "daemon/estimate/attitude.hpp"
#include "daemon/estimate/gyro_bias.hpp"
#include "daemon/estimate/thermal_model.hpp"
#include "daemon/telemetry/records.hpp"
#include "drivers/common/samples.hpp"

namespace pointing::telemetry {
class TelemetryLogger;
}

namespace pointing::app {

// I/O thread → RT thread notices (faults, state changes) that the RT thread forwards to telemetry,
// so the logger keeps a single producer.
struct IoEvent {
  std::int64_t t_mono_ns = 0;
  telemetry::EventCode code = telemetry::EventCode::info;
  telemetry::Severity severity = telemetry::Severity::info;
  std::int64_t value = 0;
  char text[46] = "";
};

struct PipelineQueues {
  SpscQueue<OperatorCommand, 16> commands;
  SpscQueue<ImuSample, 256> imu;
  SpscQueue<MagSample, 64> mag;
  SpscQueue<GpsFix, 8> gps;
  SpscQueue<estimate::StarAttitude, 8> star_camera;  // solutions in the local frame (StarSolutionFeed)
  SpscQueue<AzServoState, 32> az_state;
  SpscQueue<AzServoCommand, 32> az_commands;
  SpscQueue<ElServoCommand, 32> el_commands;
  SpscQueue<IoEvent, 32> events;
};

class Pipeline : public RtStage {
 public:
  // sky: published by the SkyService (may be null in tests: no target). logger may be null.
  Pipeline(PipelineQueues& queues, const config::DaemonConfig& config, const Seqlock<SkySnapshot>* sky,
           telemetry::TelemetryLogger* logger, CalibrationQueues* calibration = nullptr);
  ~Pipeline() override;
  std::int64_t tick(const TickInfo& info) noexcept override;
  bool snapshot(PipelineSnapshot& out) const noexcept { return published_.load(out); }

 private:
  // What the sky says the target is now (ok false when there is no sky or no target).
  struct TargetNow {
    sky::ObservedPlace place{};
    bool ok = false;
  };
  // One tick, in order: commands, calibrations and samples in; the estimate and the target into the
  // controller's inputs; the step; its bookkeeping; the servo commands out; the status snapshot.
  void drain_commands() noexcept;
  void drain_calibrations() noexcept;
  TargetNow target_now(std::int64_t utc_ns) noexcept;
  control::ControlInputs control_inputs(const TickInfo& info, const estimate::AttitudeEstimate& est,
                                        const TargetNow& target) const noexcept;
  void after_step(const TickInfo& info, const control::ControlOutputs& out, std::int64_t utc_ns) noexcept;
  std::int64_t send(const control::ControlOutputs& out) noexcept;  // the loop's latency
  void publish_snapshot(const estimate::AttitudeEstimate& est, const control::ControlInputs& in,
                        const control::ControlOutputs& out, const TargetNow& target,
                        std::int64_t utc_ns) noexcept;
  void snapshot_attitude(const estimate::AttitudeEstimate& est, const control::ControlInputs& in) noexcept;
  void drain_samples(std::int64_t utc_offset_ns) noexcept;
  void drain_star_camera(telemetry::UtcStamp stamp) noexcept;
  void refresh_sky() noexcept;
  void log_tick(const TickInfo& info, const estimate::AttitudeEstimate& est,
                const control::ControlOutputs& out, std::int64_t latency_ns, std::int64_t utc_ns) noexcept;
  std::int64_t utc_now(std::int64_t t_mono_ns) const noexcept;
  telemetry::UtcSource utc_source() const noexcept;

  PipelineQueues& q_;
  bool paper_ = false;           // either paper baseline
  bool paper_as_coded_ = false;  // the paper baseline as first coded (docs/VALIDATION.md)
  bool paper_declination_set_ = false;
  std::unique_ptr<estimate::AttitudeEstimator> estimator_;
  std::unique_ptr<estimate::GyroBiasCapture> bias_capture_;
  bool bias_capture_active_ = false;
  control::PointingController controller_;
  const Seqlock<SkySnapshot>* sky_source_;
  std::uint64_t sky_version_ = 0;
  SkySnapshot sky_{};
  bool have_sky_ = false;
  telemetry::TelemetryLogger* logger_;
  CalibrationQueues* calibration_;
  bool mag_cal_requested_ = false;
  bool gyro_capture_ended_ = false;  // the start-up capture finished (or gave up) this tick
  bool mag_spin_running() const {
    return controller_.mode() == control::Mode::calibrating &&
           controller_.calibration() == control::CalibrationKind::mag_spin;
  }
  static constexpr int kCalibrateWaitTicks = 6000;  // 30 s at 200 Hz
  int calibrate_wait_ticks_ = 0;
  control::Mode last_mode_ =
      control::Mode::init;  // an operator asked; points flow while the mode is calibrating
  Eigen::Quaterniond q_imu_chip_to_elev_ = Eigen::Quaterniond::Identity();
  estimate::ThermalModel thermal_{};  // the accelerometer calibration's, ours only

  AzServoState az_state_{};
  bool have_az_state_ = false;
  std::int64_t az_state_stale_after_ns_ = 200'000'000;
  ImuSample last_imu_{};
  bool have_imu_ = false;
  // An IMU silent this long (lost, stuck, its bus failing) leaves no attitude: the loop holds
  // rather than steer on one that no longer moves with the payload.
  std::int64_t imu_stale_after_ns_ = 200'000'000;
  std::int64_t newest_sample_ns_ = 0;
  double el_joint_est_rad_ = 0.0;
  std::int64_t gps_fix_latency_ns_ = 0;  // DevicesConfig::gps.fix_latency_s
  control::CommandInput pending_command_{};
  bool hold_requested_ = false;
  control::PointingModel pointing_model_;  // the sky alignment, applied to the estimate
  std::uint64_t last_overruns_ = 0;
  std::int64_t last_wake_ns_ = 0;

  PipelineSnapshot snap_;
  Seqlock<PipelineSnapshot> published_;
};

}  // namespace pointing::app
