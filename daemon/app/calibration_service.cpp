#include "daemon/app/calibration_service.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "daemon/common/mono_clock.hpp"

namespace pointing::app {
namespace {
constexpr const char* kFileName = "mag_calibration.json";
}  // namespace

CalibrationService::CalibrationService(boost::asio::io_context& io, StateStore& state,
                                       CalibrationQueues& queues, const Seqlock<SkySnapshot>& sky,
                                       double timeout_s)
    : io_(io), state_(state), q_(queues), sky_(sky), timeout_s_(timeout_s), timer_(io) {}

std::string CalibrationService::path() const { return state_.path(kFileName); }

std::optional<estimate::MagCalibration> CalibrationService::load_stored() {
  const auto text = state_.read(kFileName);
  if (!text) {
    spdlog::info(
        "no stored magnetometer calibration at {}: heading is uncorrected until one is made "
        "(pointingctl calibrate)",
        path());
    return std::nullopt;
  }
  try {
    auto c = estimate::parse_mag_calibration(*text);
    if (!c.valid) throw std::runtime_error("marked invalid");
    spdlog::info("magnetometer calibration loaded from {} ({} samples, residual {:.2f} uT)", path(),
                 c.samples, c.residual_rms_ut);
    current_ = c;
    return c;
  } catch (const std::exception& e) {
    spdlog::error("magnetometer calibration {} unreadable: {} (ignored)", path(), e.what());
    return std::nullopt;
  }
}

void CalibrationService::begin() {
  collector_.clear();
  MagCalPoint p;
  while (q_.points.pop(p)) {
  }
  active_ = true;
  started_mono_ns_ = mono_now_ns();
  ++attempts_;
  spdlog::info("magnetometer calibration: spinning the azimuth axis");
}

void CalibrationService::start() { arm(); }
void CalibrationService::stop() { timer_.cancel(); }

void CalibrationService::arm() {
  timer_.expires_after(std::chrono::milliseconds(100));
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    service();
    arm();
  });
}

void CalibrationService::service() {
  MagCalPoint p;
  while (q_.points.pop(p)) {
    if (active_) collector_.add(p.sample, p.az_joint_rad);
  }
  if (!active_) return;
  if (collector_.has_full_turn()) {
    SkySnapshot sky;
    estimate::MagFitInputs inputs;
    if (sky_.load(sky) && sky.declination_valid) {
      inputs.wmm_field_ut = sky.field_ut;
      inputs.wmm_inclination_deg = sky.inclination_deg;
      inputs.created_unix_s = sky.utc_at(mono_now_ns()) / 1'000'000'000;
    }
    estimate::MagFitError err{};
    auto fit = estimate::fit_ellipsoid(collector_.samples(), inputs, &err);
    if (fit) {
      finish(fit, "");
    } else {
      static constexpr const char* kWhy[] = {
          "too few samples", "degenerate samples (did the azimuth axis turn?)", "not an ellipsoid"};
      finish(std::nullopt, kWhy[static_cast<int>(err)]);
    }
    return;
  }
  if (ns_to_s(mono_now_ns() - started_mono_ns_) > timeout_s_) {
    finish(std::nullopt,
           fmt::format("timed out after {:.0f} s with {} of {} azimuth bins covered", timeout_s_,
                       collector_.bins_covered(), estimate::MagCalCollector::kBins));
  }
}

void CalibrationService::finish(std::optional<estimate::MagCalibration> result, const std::string& why) {
  active_ = false;
  MagCalibrationPod pod;
  if (result) {
    pod = to_pod(*result);
    current_ = result;
    last_result_ =
        fmt::format("ok: {} samples, residual {:.2f} uT, field {:.1f} uT (WMM {:.1f})", result->samples,
                    result->residual_rms_ut, result->fitted_field_ut, result->wmm_field_ut);
    if (const std::string err = state_.store(kFileName, estimate::serialise(*result)); !err.empty()) {
      spdlog::error("magnetometer calibration: {}", err);
    }
    spdlog::info("magnetometer calibration {}", last_result_);
  } else {
    pod.valid = false;
    last_result_ = "failed: " + why;
    spdlog::error("magnetometer calibration {}", last_result_);
  }
  q_.results.push(pod);
}

nlohmann::json CalibrationService::status() const {
  nlohmann::json j;
  j["active"] = active_;
  j["attempts"] = attempts_;
  j["bins_covered"] = collector_.bins_covered();
  j["last_result"] = last_result_.empty() ? nlohmann::json() : nlohmann::json(last_result_);
  if (current_) {
    j["magnetometer"] = {
        {"offset_ut", {current_->offset_ut.x(), current_->offset_ut.y(), current_->offset_ut.z()}},
        {"samples", current_->samples},
        {"residual_rms_ut", current_->residual_rms_ut},
        {"fitted_field_ut", current_->fitted_field_ut},
        {"wmm_field_ut", current_->wmm_field_ut},
        {"created_unix_s", current_->created_unix_s}};
  } else {
    j["magnetometer"] = nullptr;
  }
  j["file"] = path();
  return j;
}

}  // namespace pointing::app
