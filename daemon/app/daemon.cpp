#include "daemon/app/daemon.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "daemon/app/target_request.hpp"
#include "daemon/app/version.hpp"
#include "daemon/common/angles.hpp"
#include "daemon/common/mono_clock.hpp"

namespace pointing::app {

namespace {
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
nlohmann::json summary_us(const PercentileSummary& s) {
  if (s.samples == 0) return nullptr;
  return {{"p50_us", static_cast<double>(s.p50_ns) / 1e3},
          {"p99_us", static_cast<double>(s.p99_ns) / 1e3},
          {"max_us", static_cast<double>(s.max_ns) / 1e3},
          {"lifetime_max_us", static_cast<double>(s.lifetime_max_ns) / 1e3},
          {"samples", s.samples}};
}
}  // namespace

namespace {
// By default root and the user the daemon runs as (the service user) may command.
status::CommandPolicy command_policy(const config::DaemonSettings& d) {
  status::CommandPolicy p;
  p.uids = d.command_uids.value_or(std::vector<std::uint32_t>{0});
  if (!d.command_uids && ::geteuid() != 0) p.uids.push_back(::geteuid());
  p.groups = d.command_groups;
  return p;
}

status::StatusServerSettings status_settings(const config::DaemonSettings& d) {
  status::StatusServerSettings s;
  s.socket_path = d.socket_path;
  s.socket_mode = d.socket_mode;
  s.max_clients = d.max_clients;
  s.idle_timeout_s = d.client_idle_timeout_s;
  s.command_policy = command_policy(d);
  return s;
}

config::DaemonConfig with_paths(config::DaemonConfig c) {
  c.telemetry.dir = c.daemon.log_dir;  // --log-dir may have overridden it after parsing
  return c;
}
}  // namespace

Daemon::Daemon(config::DaemonConfig config)
    : config_(with_paths(std::move(config))),
      signals_(io_),
      io_tick_timer_(io_),
      status_line_timer_(io_),
      queues_(std::make_unique<PipelineQueues>()),
      logger_(config_.telemetry),
      sky_(io_, config_.sky),
      devices_(io_, config_.devices, *queues_),
      star_feed_(sky_, queues_->star_camera),
      calibration_queues_(std::make_unique<CalibrationQueues>()),
      state_(config_.daemon.state_dir),
      calibration_(io_, state_, *calibration_queues_, sky_.published()),
      accel_calibration_(state_, calibration_queues_->accel_results, sky_.published()),
      alignment_(state_),
      rt_loop_(
          RtLoopSettings{config_.daemon.loop_rate_hz, config_.daemon.rt_priority, config_.daemon.rt_cpu}),
      status_server_(io_, status_settings(config_.daemon)) {
  // A calibration made before flight (and kept in the state directory) is the estimator's start.
  if (auto stored = calibration_.load_stored()) {
    config_.estimate.ours.mag_calibration = *stored;
    config_.estimate.paper.mag_calibration = *stored;
  }
  if (auto stored = accel_calibration_.load_stored()) {
    config_.estimate.ours.accel_correction = stored->correction;
    config_.estimate.paper.accel_correction = stored->correction;
  }
  pipeline_ =
      std::make_unique<Pipeline>(*queues_, config_, &sky_.published(), &logger_, calibration_queues_.get());
  // The sky alignment kept from the pad reaches the RT thread as its first command.
  if (auto model = alignment_.load_stored()) {
    OperatorCommand cmd{OperatorCommandKind::set_pointing_model};
    cmd.pointing_model = *model;
    queues_->commands.push(cmd);
  }
}

Daemon::~Daemon() { rt_loop_.stop(); }

nlohmann::json Daemon::status_json() {
  using nlohmann::json;
  PipelineSnapshot s;
  const bool have = pipeline_->snapshot(s);
  LoopTiming t;
  const bool have_timing = rt_loop_.timing(t);
  json j;
  j["ok"] = true;
  j["version"] = kVersion;
  j["uptime_s"] = ns_to_s(mono_now_ns() - start_mono_ns_);
  j["pid"] = static_cast<long>(::getpid());  // a restart shows as a new pid, whatever the uptimes
  j["config_file"] = config_.source_file;
  j["algorithms"] = config::to_string(config_.daemon.algorithms);
  j["state"] = have ? json(s.state) : json();
  j["sky"] = sky_.status();
  j["time_source"] = j["sky"]["utc_source"];
  j["gps_fix"] = sky_.last_fix_json();
  j["calibration"] = have ? json{{"gyro_bias_captured", s.gyro_bias_captured},
                                 {"gyro_bias_capture_active", s.bias_capture_active},
                                 {"gyro_bias_dps", number_or_null(s.gyro_bias_dps)}}
                          : json();
  j["attitude"] = have ? json{{"boresight_az_deg", number_or_null(s.boresight_az_deg)},
                              {"boresight_el_deg", number_or_null(s.boresight_el_deg)},
                              {"base_tilt_deg", number_or_null(s.base_tilt_deg)},
                              {"sigma_heading_deg", number_or_null(s.sigma_heading_deg)},
                              {"sigma_tilt_deg", number_or_null(s.sigma_tilt_deg)},
                              {"declination_deg", number_or_null(s.declination_deg)},
                              {"heading_sync_offset_deg", s.heading_sync_offset_deg},
                              {"inclination_deg", number_or_null(s.inclination_deg)},
                              {"velocity_aided", s.velocity_aided},
                              {"velocity_north_mps", number_or_null(s.velocity_north_mps)},
                              {"velocity_east_mps", number_or_null(s.velocity_east_mps)},
                              {"gps_extra_latency_s", s.gps_extra_latency_s},
                              {"at_rest", s.at_rest},
                              {"accel_rejected", s.accel_rejected},
                              {"mag_rejected", s.mag_rejected}}
                       : json();
  if (config_.devices.star_camera_enabled) {
    json star = star_feed_.status();
    star["applied"] = have ? json(s.star_applied) : json();
    star["gated"] = have ? json(s.star_gated) : json();
    star["reopened"] = have ? json(s.star_reopened) : json();
    star["too_old"] = have ? json(s.star_too_old) : json();
    star["last_residual_arcsec"] = have ? number_or_null(s.star_last_residual_arcsec) : json();
    j["star_camera"] = star;
  }
  j["target"] = (have && s.target_name[0]) ? json{{"name", s.target_name},
                                                  {"az_deg", number_or_null(s.target_az_deg)},
                                                  {"el_deg", number_or_null(s.target_el_deg)},
                                                  {"az_rate_dps", number_or_null(s.target_az_rate_dps)},
                                                  {"el_rate_dps", number_or_null(s.target_el_rate_dps)}}
                                           : json();
  j["errors"] = have ? json{{"pointing_error_deg", number_or_null(s.error_deg)}} : json();
  // The estimated boresight on the sky: what a planetarium program (the INDI driver) shows.
  j["pointing"] = have ? sky_.pointing_json(s.boresight_az_deg, s.boresight_el_deg) : json();
  j["joints"] = have ? json{{"az_joint_deg", number_or_null(s.az_joint_deg)},
                            {"el_joint_deg", number_or_null(s.el_joint_deg)},
                            {"az_command_rate_dps", number_or_null(s.az_command_rate_dps)},
                            {"el_command_deg", number_or_null(s.el_command_deg)}}
                     : json();
  json loop;
  loop["rate_hz"] = config_.daemon.loop_rate_hz;
  loop["realtime"] = rt_loop_.realtime();
  loop["rt_refusal"] = rt_loop_.rt_refusal().empty() ? json() : json(rt_loop_.rt_refusal());
  loop["memory_locked"] = memory_lock_refusal_.empty();
  if (!memory_lock_refusal_.empty()) loop["memory_lock_refusal"] = memory_lock_refusal_;
  if (have_timing) {
    loop["ticks"] = t.ticks;
    loop["overruns"] = t.overruns;
    loop["missed_periods"] = t.missed_periods;
    loop["period"] = summary_us(t.period);
    loop["compute"] = summary_us(t.compute);
    loop["latency"] = summary_us(t.latency);
    loop["lateness"] = summary_us(t.lateness);
  }
  j["loop"] = loop;
  j["health"] = health_ ? health_->status() : json();
  const auto& c = status_server_.counters();
  json faults;
  faults["queues"] = {{"commands_dropped", queues_->commands.dropped()},
                      {"imu_dropped", queues_->imu.dropped()},
                      {"mag_dropped", queues_->mag.dropped()},
                      {"gps_dropped", queues_->gps.dropped()},
                      {"star_camera_dropped", queues_->star_camera.dropped()},
                      {"az_state_dropped", queues_->az_state.dropped()},
                      {"az_commands_dropped", queues_->az_commands.dropped()},
                      {"el_commands_dropped", queues_->el_commands.dropped()}};
  faults["status_socket"] = {{"requests", c.requests},
                             {"oversized", c.oversized},
                             {"bad_json", c.bad_json},
                             {"unknown_command", c.unknown_command},
                             {"rejected_too_many", c.rejected_too_many},
                             {"dropped_idle", c.dropped_idle},
                             {"dropped_flood", c.dropped_flood},
                             {"dropped_slow_reader", c.dropped_slow_reader},
                             {"refused_commands", c.refused_commands},
                             {"accept_errors", c.accept_errors},
                             {"clients", c.clients}};
  j["faults"] = faults;
  j["devices"] = devices_.status();
  j["calibration_service"] = calibration_.status();
  j["imu_die_temperature_c"] = accel_calibration_.die_temperature_json();
  j["accel_calibration_service"] = accel_calibration_.status();
  j["alignment"] = alignment_.status();
  j["state_dir"] = state_.status();
  {
    const auto ts = logger_.stats();
    j["telemetry"] = {{"dir", config_.telemetry.dir},
                      {"current_file", ts.current_file},
                      {"records_written", ts.records_written},
                      {"records_dropped", ts.records_dropped},
                      {"records_discarded", ts.records_discarded},
                      {"bytes_written", ts.bytes_written},
                      {"files_created", ts.files_created},
                      {"files_deleted", ts.files_deleted},
                      {"syncs", ts.syncs},
                      {"io_errors", ts.io_errors},
                      {"degraded", ts.degraded},
                      {"last_error", ts.last_error.empty() ? json() : json(ts.last_error)},
                      {"free_bytes", ts.free_bytes},
                      {"logger_cpu_s", static_cast<double>(ts.logger_cpu_ns) / 1e9}};
  }
  j["samples"] = have ? json{{"imu", s.imu_samples},
                             {"mag", s.mag_samples},
                             {"gps", s.gps_fixes},
                             {"servo", s.servo_states},
                             {"operator_commands", s.operator_commands}}
                      : json();
  return j;
}

void Daemon::register_commands() {
  using status::Access;
  status_server_.add_command("status", Access::read_only,
                             [this](const nlohmann::json&) { return status_json(); });
  status_server_.add_command("ping", Access::read_only, [](const nlohmann::json&) {
    return nlohmann::json{{"ok", true}};
  });
  auto push = [this](OperatorCommand cmd) {
    cmd.t_mono_ns = mono_now_ns();
    if (!queues_->commands.push(cmd)) throw std::invalid_argument("command queue full; try again");
    return nlohmann::json{{"ok", true}};
  };
  status_server_.add_command("stow", Access::commanding, [this, push](const nlohmann::json&) {
    sky_.set_stow(true);
    return push({OperatorCommandKind::stow});
  });
  status_server_.add_command("hold", Access::commanding,
                             [push](const nlohmann::json&) { return push({OperatorCommandKind::hold}); });
  status_server_.add_command("resume", Access::commanding, [this, push](const nlohmann::json& r) {
    // Back to the observing plan, or (keep_target: an INDI unpark or track-on) to the target set.
    if (r.value("keep_target", false)) {
      sky_.set_stow(false);
    } else {
      sky_.clear_override();
    }
    return push({OperatorCommandKind::resume});
  });
  status_server_.add_command("sync", Access::commanding,
                             [this, push](const nlohmann::json& r) { return sync(r, push); });
  status_server_.add_command("alignment", Access::read_only, [this](const nlohmann::json&) {
    return nlohmann::json{{"ok", true}, {"alignment", alignment_.status()}};
  });
  status_server_.add_command("alignment_clear", Access::commanding,
                             [this, push](const nlohmann::json&) { return clear_alignment(push); });
  status_server_.add_command("calibrate", Access::commanding, [this, push](const nlohmann::json& r) {
    const auto sensor = r.find("sensor");
    if (sensor != r.end() && !sensor->is_string()) {
      throw std::invalid_argument("calibrate: \"sensor\" must be \"magnetometer\" or \"accelerometer\"");
    }
    const std::string what = sensor != r.end() ? sensor->get<std::string>() : "magnetometer";
    if (what == "accelerometer") {
      const auto step = r.find("step");
      const std::string s = step != r.end() && step->is_string() ? step->get<std::string>() : "";
      if (s == "capture") return accel_calibration_.capture();
      if (s == "fit") return accel_calibration_.fit();
      if (s == "reset") return accel_calibration_.reset();
      throw std::invalid_argument(
          "calibrate accelerometer: \"step\" must be \"capture\", \"fit\" or \"reset\"");
    }
    if (what != "magnetometer") {
      throw std::invalid_argument("calibrate: \"sensor\" must be \"magnetometer\" or \"accelerometer\"");
    }
    calibration_.begin();
    return push({OperatorCommandKind::calibrate_magnetometer});
  });
  status_server_.add_command("target", Access::commanding, [this, push](const nlohmann::json& r) {
    auto target = parse_target_request(r);
    if (!target) throw std::invalid_argument(target.error());
    if (auto ok = sky_.set_override(*target); !ok) throw std::invalid_argument(ok.error());
    auto reply = push({OperatorCommandKind::new_target});
    reply["target"] = target->name;
    return reply;
  });
  status_server_.add_command("schedule", Access::read_only,
                             [this](const nlohmann::json&) { return sky_.schedule(); });
  status_server_.add_command("schedule_next", Access::commanding, [this, push](const nlohmann::json&) {
    auto skipped = sky_.skip_current_observation();
    if (!skipped) throw std::invalid_argument(skipped.error());
    auto reply = push({OperatorCommandKind::new_target});
    reply["skipped"] = *skipped;
    return reply;
  });
  status_server_.add_command("schedule_resume", Access::commanding, [this, push](const nlohmann::json&) {
    sky_.clear_skips();
    return push({OperatorCommandKind::new_target});
  });
}

nlohmann::json Daemon::sync(const nlohmann::json& request,
                            const std::function<nlohmann::json(OperatorCommand)>& push) {
  std::optional<control::ModelTerms> terms;
  if (const auto m = request.find("model"); m != request.end()) {
    control::ModelTerms t;
    if (!m->is_string() || (*m != "auto" && !control::parse_model_terms(m->get<std::string>(), t))) {
      throw std::invalid_argument("sync: \"model\" must be \"auto\", \"heading\", \"offsets\" or \"full\"");
    }
    if (*m != "auto") terms = t;
  }
  auto target = parse_target_request(request);
  if (!target) throw std::invalid_argument("sync: " + target.error());
  PipelineSnapshot s;
  if (!pipeline_->snapshot(s) || !s.raw_attitude_valid || !std::isfinite(s.boresight_az_deg)) {
    throw std::invalid_argument("sync: no attitude estimate yet to correct");
  }
  auto place = sky_.observed_now(target->spec);
  if (!place) throw std::invalid_argument("sync: " + place.error());
  if (place->el_deg < 0.0) throw std::invalid_argument("sync: " + target->name + " is below the horizon now");
  SyncRecord record;
  const double* q = s.q_raw_elev_to_ned_wxyz;
  record.sync.q_raw_elev_to_ned = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  record.sync.true_azel = {place->az_deg * kDegToRad, place->el_deg * kDegToRad};
  record.name = target->name;
  record.utc_ns = s.utc_ns;
  auto fit = alignment_.fit_with(record, terms);
  if (!fit) throw std::invalid_argument("sync refused, alignment unchanged: " + fit.error());
  OperatorCommand cmd{OperatorCommandKind::set_pointing_model};
  cmd.pointing_model = fit->model;
  auto reply = push(cmd);
  if (const std::string err = alignment_.accept(record, *fit, terms); !err.empty()) {
    reply["warning"] =
        "model applied but not yet stored (kept and retried; status.state_dir.unsaved): " + err;
  }
  reply["heading_change_deg"] = wrap_pi((place->az_deg - s.boresight_az_deg) * kDegToRad) * kRadToDeg;
  reply["elevation_difference_deg"] = place->el_deg - s.boresight_el_deg;
  reply["alignment"] = alignment_.status();
  spdlog::info(
      "synced on {}: {} sync(s), {} terms: az {:+.3f} el {:+.3f} collimation {:+.3f} deg, RMS {:.3f} deg",
      target->name, reply["alignment"]["syncs"].get<std::size_t>(), control::to_string(fit->terms),
      fit->model.az_offset_rad * kRadToDeg, fit->model.el_offset_rad * kRadToDeg,
      fit->model.collimation_rad * kRadToDeg, fit->rms_rad * kRadToDeg);
  return reply;
}

nlohmann::json Daemon::clear_alignment(const std::function<nlohmann::json(OperatorCommand)>& push) {
  auto reply = push({OperatorCommandKind::set_pointing_model});  // all terms zero
  if (const std::string err = alignment_.clear(); !err.empty()) {
    reply["warning"] =
        "model cleared but its file not yet removed (retried; status.state_dir.unsaved): " + err;
  }
  spdlog::info("pointing model cleared");
  reply["alignment"] = alignment_.status();
  return reply;
}

void Daemon::install_signals() {
  signals_.add(SIGTERM);
  signals_.add(SIGINT);
  signals_.add(SIGHUP);
  signals_.async_wait([this](const boost::system::error_code& ec, int sig) {
    if (ec) return;
    if (sig == SIGHUP) {
      spdlog::info("SIGHUP: reopening log files");
      logger_.reopen();
      install_signals();
      return;
    }
    begin_shutdown(sig == SIGTERM ? "SIGTERM" : "SIGINT");
  });
}

void Daemon::begin_shutdown(const char* why) {
  if (shutting_down_) return;
  shutting_down_ = true;
  spdlog::info("{}: stopping", why);
  notifier_.send("STOPPING=1");
  if (health_) health_->stop();
  rt_loop_.stop();  // at most one period; the actuators are made safe once the io_context stops
  status_server_.stop();
  io_tick_timer_.cancel();
  status_line_timer_.cancel();
  signals_.cancel();
  io_.stop();
}

void Daemon::arm_io_tick() {
  // The I/O thread's heartbeat: this timer only fires while the thread runs its handlers.
  io_tick_timer_.expires_after(std::chrono::milliseconds(100));
  io_tick_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || shutting_down_) return;
    io_ticks_.fetch_add(1, std::memory_order_relaxed);
    arm_io_tick();
  });
}

void Daemon::start_health_watchdog() {
  // Stroke systemd's watchdog only while the RT loop ticks, the I/O thread runs its
  // handlers, the logger drains and the sky service publishes.
  const std::int64_t stall_ns = s_to_ns(config_.daemon.stall_limit_s);
  // The RT loop is given fifty periods (a quarter second at least): a loop that misses that many
  // has stopped controlling the gimbal.
  const std::int64_t rt_limit_ns =
      std::max<std::int64_t>(250'000'000, s_to_ns(50.0 / config_.daemon.loop_rate_hz));
  const std::int64_t sky_limit_ns = std::max(stall_ns, s_to_ns(3.0 / config_.sky.full_update_hz));
  HealthMonitor monitor;
  monitor.watch("rt_loop", rt_limit_ns, [this] { return rt_loop_.heartbeat(); });
  monitor.watch("io_thread", stall_ns, [this] { return io_ticks_.load(std::memory_order_relaxed); });
  monitor.watch("logger", stall_ns, [this] { return logger_.stats().service_passes; });
  monitor.watch("sky_service", sky_limit_ns, [this] { return sky_.version(); });
  health_ = std::make_unique<HealthWatchdog>(notifier_, std::move(monitor));
  health_->start();
}

void Daemon::arm_status_line() {
  status_line_timer_.expires_after(std::chrono::seconds(2));
  status_line_timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec || shutting_down_) return;
    if (!state_.all_saved()) state_.retry();  // a card that refused a calibration may take it now
    PipelineSnapshot s;
    LoopTiming t;
    std::string line = "STATUS=";
    if (health_ && !health_->healthy())
      line += fmt::format("STALLED: {}; watchdog withheld; ", health_->stalled_names());
    if (pipeline_->snapshot(s)) line += fmt::format("state {}", s.state);
    if (rt_loop_.timing(t)) {
      line += fmt::format(", loop {:.0f} Hz p99 {:.0f} us, overruns {}{}", t.rate_hz,
                          static_cast<double>(t.period.p99_ns) / 1e3, t.overruns,
                          t.realtime ? "" : " (NOT real-time)");
    }
    notifier_.send(line);
    arm_status_line();
  });
}

int Daemon::run() {
  start_mono_ns_ = mono_now_ns();
  spdlog::info("pointingd {} starting with {} (algorithms: {})", kVersion, config_.source_file,
               config::to_string(config_.daemon.algorithms));
  if (config_.daemon.lock_memory) {
    memory_lock_refusal_ = lock_process_memory();
    if (!memory_lock_refusal_.empty()) spdlog::warn("{}", memory_lock_refusal_);
  }
  register_commands();
  if (auto r = logger_.start(); !r) {
    spdlog::error("telemetry: {}", r.error());
    return 1;
  }
  sky_.set_state_file(config_.daemon.state_dir + "/runtime_target.json");
  sky_.start();
  calibration_.start();
  devices_.set_gps_listener([this](const GpsFix& fix) { sky_.on_gps_fix(fix); });
  devices_.set_star_camera_listener(
      [this](const drivers::starcam::StarcamReport& r) { star_feed_.on_report(r); });
  devices_.set_imu_listener([this](const ImuSample& s) { accel_calibration_.on_imu(s); });
  const auto device_problems = devices_.start();  // each already logged, naming device, bus, address
  if (auto r = status_server_.start(); !r) {
    spdlog::error("{}", r.error());
    return 1;
  }
  install_signals();
  if (auto r = rt_loop_.start(*pipeline_); !r) {
    spdlog::error("{}", r.error());
    return 1;
  }
  if (!rt_loop_.realtime()) {
    spdlog::warn("*** RUNNING WITHOUT REAL-TIME SCHEDULING: {} — loop timing will suffer ***",
                 rt_loop_.rt_refusal());
  } else {
    spdlog::info("RT loop at {} Hz, SCHED_FIFO priority {}", config_.daemon.loop_rate_hz,
                 config_.daemon.rt_priority);
  }
  notifier_.send(fmt::format(
      "READY=1\nSTATUS=running, RT loop at {} Hz{}{}", config_.daemon.loop_rate_hz,
      rt_loop_.realtime() ? "" : " (NOT real-time)",
      device_problems.empty() ? "" : fmt::format(", {} device(s) missing", device_problems.size())));
  arm_io_tick();
  start_health_watchdog();
  arm_status_line();
  spdlog::info("status socket {}", status_server_.path());
  io_.run();
  if (health_) health_->stop();
  rt_loop_.stop();
  sky_.stop();
  calibration_.stop();
  for (const auto& problem : devices_.safe_stop()) spdlog::error("safe stop: {}", problem);
  logger_.stop();  // drains the queue, writes and syncs the rest
  spdlog::info("stopped");
  return exit_code_;
}

}  // namespace pointing::app
