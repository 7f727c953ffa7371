// APP-14: the six-position procedure as the socket drives it — captures fed by the IMU
// listener, refusals named, the fit stored with its provenance and handed to the RT loop, the stored
// file loaded at the next start (and a corrupt one refused, naming it).
#include "daemon/app/accel_calibration_service.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "daemon/common/angles.hpp"
#include "tests/models/sensors/imu_model.hpp"

namespace pointing::app {
namespace {

namespace fs = std::filesystem;
constexpr double kG = sensors::kStandardGravityMps2;

struct Fixture {
  fs::path dir = fs::temp_directory_path() / ("accel-cal-" + std::to_string(::getpid()));
  StateStore state{dir.string()};
  SpscQueue<AccelCorrectionPod, 4> results;
  Seqlock<SkySnapshot> sky;
  sensors::ImuModelConfig chip;
  std::unique_ptr<sensors::ImuModel> imu;
  std::int64_t t_ns = 0;

  Fixture() {
    fs::remove_all(dir);
    chip.accel_offset_mg = Eigen::Vector3d(42.0, -35.0, 61.0);
    chip.accel_scale_error = Eigen::Vector3d(0.021, -0.012, 0.027);
    imu = std::make_unique<sensors::ImuModel>(chip, 99);
  }
  ~Fixture() { fs::remove_all(dir); }

  // Rest the payload with `up` (chip axes) pointing up and feed the service until the capture ends.
  void rest(AccelCalibrationService& s, Eigen::Vector3d up, double wobble_dps = 0.0, double temp_c = 25.0) {
    up.normalize();
    for (int i = 0; i < 1200; ++i) {
      const double w = wobble_dps * std::sin(0.03 * i) * kDegToRad;
      s.on_imu(imu->sample(t_ns += 5'000'000, up * kG, Eigen::Vector3d(w, 0, 0), temp_c));
    }
  }
  void six_poses(AccelCalibrationService& s, double temp_c) {
    const Eigen::Vector3d faces[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const auto& up : faces) {
      s.capture();
      rest(s, up + Eigen::Vector3d(0.02, 0.03, -0.01), 0.0, temp_c);
    }
  }
};

TEST(AccelCalibrationService, SixPosesThenFitStoresHandsOverAndReloads) {
  Fixture f;
  AccelCalibrationService s(f.state, f.results, f.sky);
  EXPECT_FALSE(s.load_stored());  // a fresh payload: nothing stored yet

  // Fitting too early is refused, naming what is missing.
  try {
    s.fit();
    FAIL() << "a fit without poses must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at least 6 poses"), std::string::npos) << e.what();
  }

  const Eigen::Vector3d faces[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& up : faces) {
    s.capture();
    EXPECT_THROW(s.capture(), std::invalid_argument);  // one capture at a time
    f.rest(s, up + Eigen::Vector3d(0.02, 0.03, -0.01));
  }
  // A hand-held attempt is refused and not kept.
  s.capture();
  f.rest(s, {1, 1, 0}, 15.0);
  EXPECT_NE(s.status()["last_result"].get<std::string>().find("refused: not still"), std::string::npos)
      << s.status().dump();
  EXPECT_EQ(s.status()["poses_g"].size(), 6u);

  const auto reply = s.fit();
  EXPECT_TRUE(reply["ok"].get<bool>());
  AccelCorrectionPod pod;
  ASSERT_TRUE(f.results.pop(pod));  // handed to the RT loop
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(pod.offset_mps2[i] / kG * 1e3, f.chip.accel_offset_mg[i], 0.5);
    EXPECT_NEAR(pod.gain[i], 1.0 / (1.0 + f.chip.accel_scale_error[i]), 5e-4);
  }
  const auto st = s.status();
  EXPECT_TRUE(st["accelerometer"]["within_datasheet"].get<bool>());
  EXPECT_EQ(st["poses_g"].size(), 0u);  // the poses are consumed by the fit
  ASSERT_TRUE(fs::exists(f.dir / "accel_calibration.json"));
  EXPECT_FALSE(fs::exists(f.dir / "accel_calibration.json.tmp"));

  // The next start loads it.
  AccelCalibrationService next(f.state, f.results, f.sky);
  const auto loaded = next.load_stored();
  ASSERT_TRUE(loaded);
  EXPECT_NEAR(loaded->correction.offset_mps2.x(), pod.offset_mps2[0], 1e-12);
  EXPECT_EQ(loaded->poses, 6u);
  EXPECT_FALSE(next.status()["accelerometer"].is_null());
}

TEST(AccelCalibrationService, CorruptStoredFileIsRefusedAndResetDropsPoses) {
  Fixture f;
  fs::create_directories(f.dir);
  std::ofstream(f.dir / "accel_calibration.json")
      << R"({"format":"pointingd-accel-calibration-1","gain":[1,1]})";
  AccelCalibrationService s(f.state, f.results, f.sky);
  EXPECT_FALSE(s.load_stored());
  EXPECT_TRUE(s.status()["accelerometer"].is_null());
  s.capture();
  f.rest(s, {0, 0, -1});
  EXPECT_EQ(s.status()["poses_g"].size(), 1u);
  s.reset();
  EXPECT_EQ(s.status()["poses_g"].size(), 0u);
}

// A pad set and a cold-box set fit the thermal model, which reaches the RT loop, the status and the file.
TEST(AccelCalibrationService, TwoTemperatureSetsFitTheThermalModel) {
  Fixture f;
  f.chip.accel_offset_tempco_mg_per_c = Eigen::Vector3d(0.4, -0.3, 0.7);
  f.chip.gyro_bias_tempco_dps_per_c = Eigen::Vector3d(0.02, -0.01, 0.03);
  f.imu = std::make_unique<sensors::ImuModel>(f.chip, 7);
  AccelCalibrationService s(f.state, f.results, f.sky);
  f.six_poses(s, 25.0);
  f.six_poses(s, -20.0);
  const auto reply = s.fit();
  EXPECT_NE(reply["result"].get<std::string>().find("thermal model"), std::string::npos) << reply.dump();
  AccelCorrectionPod pod;
  ASSERT_TRUE(f.results.pop(pod));
  EXPECT_TRUE(pod.thermal_fitted);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(pod.accel_offset_slope_mps2_per_c[i] / kG * 1e3, f.chip.accel_offset_tempco_mg_per_c[i],
                0.02);
    EXPECT_NEAR(pod.gyro_bias_slope_rps_per_c[i] * kRadToDeg, f.chip.gyro_bias_tempco_dps_per_c[i], 2e-3);
  }
  const auto th = s.status()["thermal"];
  EXPECT_TRUE(th["fitted"].get<bool>()) << th.dump();
  EXPECT_NEAR(th["reference_temp_c"].get<double>(), 25.0, 0.01);
  AccelCalibrationService next(f.state, f.results, f.sky);
  const auto loaded = next.load_stored();
  ASSERT_TRUE(loaded);
  EXPECT_TRUE(loaded->correction.thermal.fitted);
}

// Without a thermal model a die far from the calibration's temperature is warned of, once.
TEST(AccelCalibrationService, FarFromTheCalibrationTemperatureWarnsOnce) {
  Fixture f;
  AccelCalibrationService s(f.state, f.results, f.sky);
  f.six_poses(s, 25.0);
  s.fit();
  f.rest(s, {0, 0, -1}, 0.0, 25.0 - 0.9 * kThermalWarnMarginC);
  EXPECT_TRUE(s.status()["thermal_warning"].is_null()) << s.status().dump();
  f.rest(s, {0, 0, -1}, 0.0, -5.0);
  const auto st = s.status();
  ASSERT_TRUE(st["thermal_warning"].is_string()) << st.dump();
  EXPECT_NE(st["thermal_warning"].get<std::string>().find("no thermal model"), std::string::npos);
  EXPECT_NEAR(st["die_temperature_c"].get<double>(), -5.0, 0.1);
  EXPECT_FALSE(st["thermal"]["fitted"].get<bool>());
}

}  // namespace
}  // namespace pointing::app
