#include "daemon/control/mode.hpp"

namespace pointing::control {

const char* to_string(Mode mode) {
  switch (mode) {
    case Mode::init:
      return "init";
    case Mode::calibrating:
      return "calibrating";
    case Mode::acquiring:
      return "acquiring";
    case Mode::tracking:
      return "tracking";
    case Mode::hold:
      return "hold";
    case Mode::stow:
      return "stow";
    case Mode::fault:
      return "fault";
  }
  return "unknown";
}

ModeMachine::ModeMachine(const ModeConfig& config) : cfg_(config) {}

void ModeMachine::enter(Mode mode, std::int64_t t_mono_ns) {
  if (mode != mode_) {
    mode_ = mode;
    entered_mono_ns_ = t_mono_ns;
    below_threshold_since_ns_ = -1;
  }
}

Mode ModeMachine::next(const ModeInputs& in) {
  // Priority order: fault, then stow/shutdown, then the normal flow.
  if (mode_ == Mode::fault) {
    return in.clear_fault && !in.unrecoverable_fault ? Mode::init : Mode::fault;
  }
  if (in.unrecoverable_fault) {
    return Mode::fault;
  }
  if (in.stow_requested || in.shutdown) {
    return Mode::stow;
  }
  const bool healthy = in.attitude_valid && !in.sensor_fault;
  switch (mode_) {
    case Mode::stow:
      return Mode::init;  // stow released
    case Mode::calibrating:
      if (in.calibration_done) {
        return Mode::init;
      }
      return in.sensor_fault ? Mode::hold : Mode::calibrating;
    case Mode::init:
    case Mode::hold:
      if (in.calibration_request != CalibrationKind::none && !in.sensor_fault) {
        return Mode::calibrating;  // gyro capture needs no attitude; it is how init gets one
      }
      if (!healthy) {
        return mode_ == Mode::hold && !in.target_set ? Mode::init : mode_;
      }
      return in.target_set ? Mode::acquiring : Mode::init;
    case Mode::acquiring:
    case Mode::tracking:
      if (in.calibration_request != CalibrationKind::none && !in.sensor_fault) {
        return Mode::calibrating;
      }
      if (!healthy) {
        return Mode::hold;
      }
      if (!in.target_set) {
        return Mode::init;
      }
      if (mode_ == Mode::tracking) {
        return in.pointing_error_rad > cfg_.lose_threshold_rad ? Mode::acquiring : Mode::tracking;
      }
      return Mode::acquiring;  // dwell handled in step()
    case Mode::fault:
      break;
  }
  return mode_;
}

Mode ModeMachine::step(const ModeInputs& in) {
  const Mode before = mode_;
  const Mode target = next(in);
  if (target == Mode::calibrating && before != Mode::calibrating) {
    calibration_ = in.calibration_request;
  } else if (target != Mode::calibrating) {
    calibration_ = CalibrationKind::none;
  }
  enter(target, in.t_mono_ns);
  if (mode_ == Mode::acquiring && before == Mode::acquiring) {
    // Tracking once the error has stayed below the threshold for the whole dwell.
    if (in.pointing_error_rad < cfg_.acquire_threshold_rad) {
      if (below_threshold_since_ns_ < 0) {
        below_threshold_since_ns_ = in.t_mono_ns;
      } else if (static_cast<double>(in.t_mono_ns - below_threshold_since_ns_) * 1e-9 >=
                 cfg_.acquire_dwell_s) {
        enter(Mode::tracking, in.t_mono_ns);
      }
    } else {
      below_threshold_since_ns_ = -1;
    }
  } else if (mode_ == Mode::acquiring && in.pointing_error_rad < cfg_.acquire_threshold_rad) {
    below_threshold_since_ns_ = in.t_mono_ns;
  }
  return mode_;
}

}  // namespace pointing::control
