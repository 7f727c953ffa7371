#pragma once
// Plain-data forms of the magnetometer calibration traffic between the RT loop and the
// calibration service (Eigen types are not trivially copyable, so they do not cross SPSC queues).
#include <cstdint>

#include "daemon/estimate/mag_calibration.hpp"
#include "drivers/common/samples.hpp"

namespace pointing::app {

// One magnetometer sample taken during the calibration spin, with the encoder's joint angle.
struct MagCalPoint {
  MagSample sample;
  double az_joint_rad = 0.0;
};

struct MagCalibrationPod {
  double offset_ut[3] = {0, 0, 0};
  double soft_iron_inv[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major
  double field_ut = 0.0;
  bool valid = false;  // false: the calibration failed (the spin still ends)
};

inline MagCalibrationPod to_pod(const estimate::MagCalibration& c) {
  MagCalibrationPod p;
  for (int i = 0; i < 3; ++i) p.offset_ut[i] = c.offset_ut[i];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) p.soft_iron_inv[r * 3 + k] = c.soft_iron_inv(r, k);
  p.field_ut = c.field_ut;
  p.valid = c.valid;
  return p;
}

inline estimate::MagCalibration from_pod(const MagCalibrationPod& p) {
  estimate::MagCalibration c;
  for (int i = 0; i < 3; ++i) c.offset_ut[i] = p.offset_ut[i];
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.soft_iron_inv(r, k) = p.soft_iron_inv[r * 3 + k];
  c.field_ut = p.field_ut;
  c.valid = p.valid;
  return c;
}

}  // namespace pointing::app
