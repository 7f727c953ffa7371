#include "daemon/app/accel_calibration_service.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

#include "daemon/common/angles.hpp"
#include "daemon/common/mono_clock.hpp"

namespace pointing::app {
namespace {
constexpr const char* kFileName = "accel_calibration.json";
}  // namespace
namespace {
constexpr std::size_t kMaxPoses = 24;  // six-position needs 6; a few repeats and off-axis checks at most
nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

AccelCalibrationService::AccelCalibrationService(StateStore& state, SpscQueue<AccelCorrectionPod, 4>& results,
                                                 const Seqlock<SkySnapshot>& sky)
    : state_(state), results_(results), sky_(sky) {}

std::string AccelCalibrationService::path() const { return state_.path(kFileName); }

std::optional<estimate::AccelCalibration> AccelCalibrationService::load_stored() {
  const auto text = state_.read(kFileName);
  if (!text) {
    spdlog::warn(
        "no stored accelerometer calibration at {}: the zero-g offset (up to 80 mg, ~4.6 deg of tilt) "
        "is uncorrected until one is made (pointingctl calibrate accelerometer ...)",
        path());
    return std::nullopt;
  }
  try {
    auto c = estimate::parse_accel_calibration(*text);
    spdlog::info("accelerometer calibration loaded from {} ({} poses, residual {:.2f} mg, {}{})", path(),
                 c.poses, c.residual_rms_mg,
                 c.correction.thermal.fitted
                     ? fmt::format("thermal model {:.1f}..{:.1f} °C", c.second_temp_c, c.temp_c)
                     : (std::isfinite(c.temp_c) ? fmt::format("at {:.1f} °C, no thermal model", c.temp_c)
                                                : std::string("die temperature not recorded")),
                 c.within_datasheet() ? "" : ", OUTSIDE the datasheet tolerances");
    current_ = c;
    return c;
  } catch (const std::exception& e) {
    spdlog::error("accelerometer calibration {} unreadable: {} (ignored)", path(), e.what());
    return std::nullopt;
  }
}

void AccelCalibrationService::on_imu(const ImuSample& sample) {
  if (std::isfinite(sample.temp_c)) {
    // First-order smoothing over ~100 samples (0.5 s at 200 Hz): the TEMP_OUT LSB is 1/340 °C, so this
    // is for a single garbled read, not for noise.
    die_temp_c_ = have_die_temp_ ? die_temp_c_ + 0.01 * (sample.temp_c - die_temp_c_) : sample.temp_c;
    have_die_temp_ = true;
    check_temperature();
  }
  if (!capturing_) return;
  const auto status = capture_.add(sample);
  if (status == estimate::PoseStatus::collecting) return;
  capturing_ = false;
  if (status == estimate::PoseStatus::done) {
    poses_.push_back(*capture_.result());
    const Eigen::Vector3d m = poses_.back().mean_mps2 / estimate::kStandardGravityMps2;
    last_result_ =
        fmt::format("pose {} captured: ({:.3f}, {:.3f}, {:.3f}) g", poses_.size(), m.x(), m.y(), m.z());
    spdlog::info("accelerometer calibration: {}", last_result_);
  } else {
    last_result_ = fmt::format("pose {} refused: {}", poses_.size() + 1, capture_.failure());
    spdlog::warn("accelerometer calibration: {}", last_result_);
  }
}

void AccelCalibrationService::check_temperature() {
  if (thermal_warned_ || capturing_ || !poses_.empty() || !current_) return;
  if (current_->correction.thermal.fitted || !std::isfinite(current_->temp_c)) return;
  const double off_c = die_temp_c_ - current_->temp_c;
  if (std::abs(off_c) <= kThermalWarnMarginC) return;
  thermal_warned_ = true;
  thermal_warning_ = fmt::format(
      "die temperature {:.1f} °C is {:.1f} °C from the accelerometer calibration's {:.1f} °C and the "
      "calibration "
      "has no thermal model: the zero-g offsets may have moved by up to {:.1f} mg (X, Y); repeat the "
      "six-position calibration at a second temperature (docs/OPERATIONS.md, cold box)",
      die_temp_c_, off_c, current_->temp_c, 0.5 * std::abs(off_c));
  spdlog::warn("accelerometer calibration: {}", thermal_warning_);
}

nlohmann::json AccelCalibrationService::capture() {
  if (capturing_) throw std::invalid_argument("calibrate accelerometer: a pose capture is already running");
  if (poses_.size() >= kMaxPoses) {
    throw std::invalid_argument(
        fmt::format("calibrate accelerometer: {} poses held already; fit or reset", kMaxPoses));
  }
  capture_.restart();
  capturing_ = true;
  last_result_ = fmt::format("capturing pose {}", poses_.size() + 1);
  return {{"ok", true},
          {"pose", poses_.size() + 1},
          {"samples_needed", estimate::AccelPoseLimits{}.window_samples}};
}

nlohmann::json AccelCalibrationService::fit() {
  if (capturing_)
    throw std::invalid_argument("calibrate accelerometer: wait for the running pose capture to end");
  estimate::AccelFitInputs inputs;
  SkySnapshot sky;
  if (sky_.load(sky) && sky.utc_anchor_ns != 0)
    inputs.created_unix_s = sky.utc_at(mono_now_ns()) / 1'000'000'000;
  const auto result = estimate::fit_thermal_calibration(poses_, inputs);
  if (!result.calibration) {
    last_result_ = "fit failed: " + result.error;
    spdlog::error("accelerometer calibration {}", last_result_);
    throw std::invalid_argument("calibrate accelerometer: " + result.error);
  }
  const auto& c = *result.calibration;
  store(c);
  current_ = c;
  results_.push(to_pod(c.correction));
  thermal_warned_ = false;
  thermal_warning_.clear();
  last_result_ =
      fmt::format("ok: {} poses, residual {:.2f} mg, {}{}", c.poses, c.residual_rms_mg, result.note,
                  c.within_datasheet() ? "" : " (outside the datasheet tolerances: check the mounting)");
  spdlog::info("accelerometer calibration {}", last_result_);
  poses_.clear();
  return {{"ok", true}, {"result", last_result_}, {"calibration", status()["accelerometer"]}};
}

nlohmann::json AccelCalibrationService::reset() {
  capturing_ = false;
  poses_.clear();
  last_result_ = "poses dropped";
  return {{"ok", true}};
}

void AccelCalibrationService::store(const estimate::AccelCalibration& c) {
  if (const std::string err = state_.store(kFileName, estimate::serialise(c)); !err.empty()) {
    spdlog::error("accelerometer calibration: {}", err);
  }
}

nlohmann::json AccelCalibrationService::thermal_status() const {
  const estimate::ThermalModel& t = current_->correction.thermal;
  if (!t.fitted) return {{"fitted", false}};
  constexpr double kMgPerMps2 = 1e3 / estimate::kStandardGravityMps2;
  nlohmann::json j{{"fitted", true},
                   {"reference_temp_c", t.reference_temp_c},
                   {"second_temp_c", current_->second_temp_c},
                   {"accel_offset_slope_mg_per_c", vec3(t.accel_offset_slope_mps2_per_c * kMgPerMps2)},
                   {"gyro_bias_slope_dps_per_c", vec3(t.gyro_bias_slope_rps_per_c * kRadToDeg)}};
  // What the RT loop removes from the raw samples now (the same arithmetic, for the operator).
  if (have_die_temp_) {
    j["accel_offset_change_mg"] = vec3(t.accel_offset_change_mps2(die_temp_c_) * kMgPerMps2);
    j["gyro_bias_change_dps"] = vec3(t.gyro_bias_change_rps(die_temp_c_) * kRadToDeg);
  }
  return j;
}

nlohmann::json AccelCalibrationService::status() const {
  nlohmann::json j;
  j["capturing"] = capturing_;
  j["capture_samples"] = capturing_ ? capture_.samples() : 0u;
  nlohmann::json poses = nlohmann::json::array();
  nlohmann::json temps = nlohmann::json::array();
  for (const auto& p : poses_) {
    poses.push_back(vec3(p.mean_mps2 / estimate::kStandardGravityMps2));
    temps.push_back(p.temp_c);
  }
  j["poses_g"] = poses;
  j["pose_temps_c"] = temps;
  j["die_temperature_c"] = have_die_temp_ ? nlohmann::json(die_temp_c_) : nlohmann::json();
  j["thermal_warning"] = thermal_warning_.empty() ? nlohmann::json() : nlohmann::json(thermal_warning_);
  j["last_result"] = last_result_.empty() ? nlohmann::json() : nlohmann::json(last_result_);
  if (current_) {
    j["accelerometer"] = {
        {"offset_mg", vec3(current_->correction.offset_mps2 / estimate::kStandardGravityMps2 * 1e3)},
        {"gain", vec3(current_->correction.gain)},
        {"poses", current_->poses},
        {"residual_rms_mg", current_->residual_rms_mg},
        {"within_datasheet", current_->within_datasheet()},
        {"created_unix_s", current_->created_unix_s},
        {"temp_c", std::isfinite(current_->temp_c) ? nlohmann::json(current_->temp_c) : nlohmann::json()}};
    j["thermal"] = thermal_status();
  } else {
    j["accelerometer"] = nullptr;
    j["thermal"] = nullptr;
  }
  j["file"] = path();
  return j;
}

}  // namespace pointing::app
