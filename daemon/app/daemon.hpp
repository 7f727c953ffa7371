#pragma once
// Wiring only (daemon/app/README.md): config → drivers → threads → queues; signals; sd_notify.
// The I/O thread is the thread that calls run(): it owns the io_context (device I/O, timers, the
// status socket, signals). The RT thread is RtLoop; the logger thread belongs to telemetry; the
// watchdog thread (HealthWatchdog) strokes systemd only while the others make progress.
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>

#include "daemon/app/accel_calibration_service.hpp"
#include "daemon/app/alignment_service.hpp"
#include "daemon/app/calibration_service.hpp"
#include "daemon/app/devices.hpp"
#include "daemon/app/health_watchdog.hpp"
#include "daemon/app/pipeline.hpp"
#include "daemon/app/rt_loop.hpp"
#include "daemon/app/sd_notify.hpp"
#include "daemon/app/sky_service.hpp"
#include "daemon/app/star_solution_feed.hpp"
#include "daemon/config/daemon_config.hpp"
#include "daemon/status/status_server.hpp"
#include "daemon/telemetry/logger.hpp"

namespace pointing::app {

class Daemon {
 public:
  explicit Daemon(config::DaemonConfig config);
  ~Daemon();
  // Runs until SIGTERM/SIGINT; returns the process exit code.
  int run();
  nlohmann::json status_json();

 private:
  void install_signals();
  void begin_shutdown(const char* why);
  void arm_io_tick();
  void start_health_watchdog();
  void arm_status_line();
  void register_commands();
  // "sync": the boresight points at the request's target now; the pointing model is refitted
  // with that sync and applied. "alignment_clear": drop every sync.
  nlohmann::json sync(const nlohmann::json& request,
                      const std::function<nlohmann::json(OperatorCommand)>& push);
  nlohmann::json clear_alignment(const std::function<nlohmann::json(OperatorCommand)>& push);

  config::DaemonConfig config_;
  boost::asio::io_context io_;
  boost::asio::signal_set signals_;
  boost::asio::steady_timer io_tick_timer_;
  boost::asio::steady_timer status_line_timer_;
  SdNotifier notifier_;
  std::unique_ptr<PipelineQueues> queues_;
  telemetry::TelemetryLogger logger_;
  SkyService sky_;
  Devices devices_;
  StarSolutionFeed star_feed_;
  std::unique_ptr<CalibrationQueues> calibration_queues_;
  StateStore state_;  // before the services that keep their files in it
  CalibrationService calibration_;
  AccelCalibrationService accel_calibration_;
  AlignmentService alignment_;
  std::unique_ptr<Pipeline> pipeline_;
  RtLoop rt_loop_;
  status::StatusServer status_server_;
  std::atomic<std::uint64_t> io_ticks_{0};  // the I/O thread's health heartbeat
  std::unique_ptr<HealthWatchdog> health_;
  std::int64_t start_mono_ns_ = 0;
  std::string memory_lock_refusal_;
  bool shutting_down_ = false;
  int exit_code_ = 0;
};

}  // namespace pointing::app
