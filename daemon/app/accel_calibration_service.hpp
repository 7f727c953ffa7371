#pragma once
// The six-position accelerometer calibration on the I/O thread (daemon/estimate/README.md). A ground
// procedure, driven from the status socket: the operator rests the payload in an orientation and asks
// for a capture (`pointingctl calibrate accelerometer capture`); the service averages the next IMU
// samples under AccelPoseCapture's stillness test and keeps the pose. After six or more poses (each
// chip axis up and down) `... fit` fits, scores, stores the result with its provenance in the state
// directory (write-then-rename) and hands the correction to the RT loop; `... reset` drops the poses.
// The capture taps the samples the IMU driver reads (Devices' listener). Outside a capture it follows
// the die temperature for status and, when the calibration has no thermal model, warns once (status and
// journal) when the die is more than kThermalWarnMarginC from the calibration's temperature.
// Poses at two die temperatures ≥ 10 °C apart (the set repeated after a cold box) fit a thermal model
// (estimate::fit_thermal_calibration), stored with the calibration and applied by the RT loop.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "daemon/app/accel_cal_pod.hpp"
#include "daemon/app/sky_snapshot.hpp"
#include "daemon/app/state_store.hpp"
#include "daemon/common/seqlock.hpp"
#include "daemon/common/spsc_queue.hpp"
#include "daemon/estimate/accel_calibration.hpp"

namespace pointing::app {

// Without a thermal model, a die this far from the calibration's temperature may carry a zero-g
// change of up to 0.5 mg/°C × 5 °C = 2.5 mg (X, Y; PS-MPU-6000A §6.2), 0.14° of tilt: worth a warning.
inline constexpr double kThermalWarnMarginC = 5.0;

class AccelCalibrationService {
 public:
  AccelCalibrationService(StateStore& state, SpscQueue<AccelCorrectionPod, 4>& results,
                          const Seqlock<SkySnapshot>& sky);
  // Loads state_dir/accel_calibration.json if present (nullopt: none or unreadable, reason logged).
  std::optional<estimate::AccelCalibration> load_stored();
  void on_imu(const ImuSample& sample);  // every sample the driver reads (I/O thread)

  // Socket steps. Each returns its reply; a request that cannot be met throws std::invalid_argument
  // naming why (the status server sends that back as the error).
  nlohmann::json capture();
  nlohmann::json fit();
  nlohmann::json reset();
  nlohmann::json status() const;
  // The smoothed die temperature the service follows (null before the first IMU sample).
  nlohmann::json die_temperature_json() const {
    return have_die_temp_ ? nlohmann::json(die_temp_c_) : nlohmann::json();
  }

 private:
  std::string path() const;
  void store(const estimate::AccelCalibration& calibration);

  StateStore& state_;
  SpscQueue<AccelCorrectionPod, 4>& results_;
  const Seqlock<SkySnapshot>& sky_;
  estimate::AccelPoseCapture capture_;
  bool capturing_ = false;
  std::vector<estimate::AccelPose> poses_;
  void check_temperature();
  nlohmann::json thermal_status() const;  // needs current_

  std::optional<estimate::AccelCalibration> current_;
  std::string last_result_;
  double die_temp_c_ = 0.0;  // smoothed over ~0.5 s (NaN-free: non-finite reads are skipped)
  bool have_die_temp_ = false;
  bool thermal_warned_ = false;
  std::string thermal_warning_;
};

}  // namespace pointing::app
