#include "daemon/app/accel_calibration_service.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

#include "daemon/app/state_file.hpp"
#include "daemon/common/mono_clock.hpp"

namespace pointing::app {
namespace {
constexpr std::size_t kMaxPoses = 24;  // six-position needs 6; a few repeats and off-axis checks at most
nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

AccelCalibrationService::AccelCalibrationService(std::string state_dir,
                                                 SpscQueue<AccelCorrectionPod, 4>& results,
                                                 const Seqlock<SkySnapshot>& sky)
    : state_dir_(std::move(state_dir)), results_(results), sky_(sky) {}

std::string AccelCalibrationService::path() const { return state_dir_ + "/accel_calibration.json"; }

std::optional<estimate::AccelCalibration> AccelCalibrationService::load_stored() {
  const auto text = read_state_file(path());
  if (!text) {
    spdlog::warn(
        "no stored accelerometer calibration at {}: the zero-g offset (up to 80 mg, ~4.6 deg of tilt) "
        "is uncorrected until one is made (pointingctl calibrate accelerometer ...)",
        path());
    return std::nullopt;
  }
  try {
    auto c = estimate::parse_accel_calibration(*text);
    spdlog::info("accelerometer calibration loaded from {} ({} poses, residual {:.2f} mg{})", path(), c.poses,
                 c.residual_rms_mg, c.within_datasheet() ? "" : ", OUTSIDE the datasheet tolerances");
    current_ = c;
    return c;
  } catch (const std::exception& e) {
    spdlog::error("accelerometer calibration {} unreadable: {} (ignored)", path(), e.what());
    return std::nullopt;
  }
}

void AccelCalibrationService::on_imu(const ImuSample& sample) {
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
  std::vector<Eigen::Vector3d> means;
  for (const auto& p : poses_) means.push_back(p.mean_mps2);
  estimate::AccelFitInputs inputs;
  SkySnapshot sky;
  if (sky_.load(sky) && sky.utc_anchor_ns != 0)
    inputs.created_unix_s = sky.utc_at(mono_now_ns()) / 1'000'000'000;
  const auto result = estimate::fit_accel_calibration(means, inputs);
  if (!result.calibration) {
    last_result_ = "fit failed: " + result.error;
    spdlog::error("accelerometer calibration {}", last_result_);
    throw std::invalid_argument("calibrate accelerometer: " + result.error);
  }
  const auto& c = *result.calibration;
  store(c);
  current_ = c;
  results_.push(to_pod(c.correction));
  last_result_ =
      fmt::format("ok: {} poses, residual {:.2f} mg{}", c.poses, c.residual_rms_mg,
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
  if (const std::string err = store_state_file(state_dir_, path(), estimate::serialise(c)); !err.empty()) {
    spdlog::error("accelerometer calibration: {}", err);
  }
}

nlohmann::json AccelCalibrationService::status() const {
  nlohmann::json j;
  j["capturing"] = capturing_;
  j["capture_samples"] = capturing_ ? capture_.samples() : 0u;
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& p : poses_) poses.push_back(vec3(p.mean_mps2 / estimate::kStandardGravityMps2));
  j["poses_g"] = poses;
  j["last_result"] = last_result_.empty() ? nlohmann::json() : nlohmann::json(last_result_);
  if (current_) {
    j["accelerometer"] = {
        {"offset_mg", vec3(current_->correction.offset_mps2 / estimate::kStandardGravityMps2 * 1e3)},
        {"gain", vec3(current_->correction.gain)},
        {"poses", current_->poses},
        {"residual_rms_mg", current_->residual_rms_mg},
        {"within_datasheet", current_->within_datasheet()},
        {"created_unix_s", current_->created_unix_s}};
  } else {
    j["accelerometer"] = nullptr;
  }
  j["file"] = path();
  return j;
}

}  // namespace pointing::app
