#pragma once
// Plain-data form of the accelerometer correction handed from the calibration service (I/O thread)
// to the RT loop (Eigen types are not trivially copyable, so they do not cross SPSC queues).
#include "daemon/estimate/accel_calibration.hpp"

namespace pointing::app {

struct AccelCorrectionPod {
  double offset_mps2[3] = {0, 0, 0};
  double gain[3] = {1, 1, 1};
  bool calibrated = false;
};

inline AccelCorrectionPod to_pod(const estimate::AccelCorrection& c) {
  AccelCorrectionPod p;
  for (int i = 0; i < 3; ++i) {
    p.offset_mps2[i] = c.offset_mps2[i];
    p.gain[i] = c.gain[i];
  }
  p.calibrated = c.calibrated;
  return p;
}

inline estimate::AccelCorrection from_pod(const AccelCorrectionPod& p) {
  estimate::AccelCorrection c;
  for (int i = 0; i < 3; ++i) {
    c.offset_mps2[i] = p.offset_mps2[i];
    c.gain[i] = p.gain[i];
  }
  c.calibrated = p.calibrated;
  return c;
}

}  // namespace pointing::app
