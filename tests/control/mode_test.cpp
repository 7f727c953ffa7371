// CTL-9: the mode machine, transition by transition (daemon/control/mode.hpp).
#include <gtest/gtest.h>

#include "daemon/control/mode.hpp"

namespace pointing::control {
namespace {

constexpr std::int64_t kMs = 1000000;

ModeInputs healthy_with_target(std::int64_t t_ns, double error_rad) {
  ModeInputs in;
  in.t_mono_ns = t_ns;
  in.attitude_valid = true;
  in.target_set = true;
  in.pointing_error_rad = error_rad;
  return in;
}

TEST(Mode, StartsInInitAndWaitsForAttitude) {
  ModeMachine m;
  EXPECT_EQ(m.mode(), Mode::init);
  ModeInputs in;
  in.target_set = true;  // target but no attitude yet
  EXPECT_EQ(m.step(in), Mode::init);
}

TEST(Mode, InitToAcquiringToTrackingAfterDwell) {
  ModeConfig cfg;
  cfg.acquire_dwell_s = 1.0;
  ModeMachine m(cfg);
  EXPECT_EQ(m.step(healthy_with_target(0, 0.1)), Mode::acquiring);
  // Below threshold from 10 ms; tracking only once a full second has passed.
  std::int64_t t = 10 * kMs;
  for (; t < 1005 * kMs; t += 5 * kMs) {
    EXPECT_EQ(m.step(healthy_with_target(t, 0.001)), Mode::acquiring) << t;
  }
  EXPECT_EQ(m.step(healthy_with_target(1010 * kMs, 0.001)), Mode::tracking);
}

TEST(Mode, ErrorExcursionRestartsDwell) {
  ModeMachine m;
  m.step(healthy_with_target(0, 0.1));
  m.step(healthy_with_target(10 * kMs, 0.001));
  m.step(healthy_with_target(900 * kMs, 0.001));
  m.step(healthy_with_target(905 * kMs, 0.05));  // one sample above threshold
  EXPECT_EQ(m.step(healthy_with_target(1500 * kMs, 0.001)), Mode::acquiring);
  EXPECT_EQ(m.step(healthy_with_target(2600 * kMs, 0.001)), Mode::tracking);
}

TEST(Mode, TrackingFallsBackToAcquiringWhenErrorGrows) {
  ModeMachine m;
  m.step(healthy_with_target(0, 0.0));
  m.step(healthy_with_target(2000 * kMs, 0.0));
  m.step(healthy_with_target(3100 * kMs, 0.0));
  ASSERT_EQ(m.mode(), Mode::tracking);
  EXPECT_EQ(m.step(healthy_with_target(3200 * kMs, 0.02)), Mode::tracking);  // 1.1° < 2° lose threshold
  EXPECT_EQ(m.step(healthy_with_target(3300 * kMs, 0.05)), Mode::acquiring);
}

TEST(Mode, EstimateLostHoldsThenResumes) {
  ModeMachine m;
  m.step(healthy_with_target(0, 0.1));
  ModeInputs lost = healthy_with_target(5 * kMs, 0.1);
  lost.attitude_valid = false;
  EXPECT_EQ(m.step(lost), Mode::hold);
  ModeInputs fault = healthy_with_target(10 * kMs, 0.1);
  fault.sensor_fault = true;
  EXPECT_EQ(m.step(fault), Mode::hold);
  EXPECT_EQ(m.step(healthy_with_target(15 * kMs, 0.1)), Mode::acquiring);
}

TEST(Mode, TargetClearedReturnsToInit) {
  ModeMachine m;
  m.step(healthy_with_target(0, 0.1));
  ModeInputs none = healthy_with_target(5 * kMs, 0.0);
  none.target_set = false;
  EXPECT_EQ(m.step(none), Mode::init);
}

TEST(Mode, CalibrationRequestedAndDone) {
  ModeMachine m;
  ModeInputs req;
  req.calibration_request = CalibrationKind::mag_spin;
  EXPECT_EQ(m.step(req), Mode::calibrating);
  EXPECT_EQ(m.calibration(), CalibrationKind::mag_spin);
  ModeInputs running;
  EXPECT_EQ(m.step(running), Mode::calibrating);  // stays until done
  EXPECT_EQ(m.calibration(), CalibrationKind::mag_spin);
  ModeInputs done;
  done.calibration_done = true;
  EXPECT_EQ(m.step(done), Mode::init);
  EXPECT_EQ(m.calibration(), CalibrationKind::none);
  // From tracking too.
  m.step(healthy_with_target(0, 0.1));
  ModeInputs again = healthy_with_target(5 * kMs, 0.1);
  again.calibration_request = CalibrationKind::gyro_still;
  EXPECT_EQ(m.step(again), Mode::calibrating);
}

TEST(Mode, StowOverridesAndReleases) {
  ModeMachine m;
  m.step(healthy_with_target(0, 0.1));
  ModeInputs stow = healthy_with_target(5 * kMs, 0.1);
  stow.stow_requested = true;
  EXPECT_EQ(m.step(stow), Mode::stow);
  ModeInputs shutdown = healthy_with_target(10 * kMs, 0.1);
  shutdown.shutdown = true;
  EXPECT_EQ(m.step(shutdown), Mode::stow);
  EXPECT_EQ(m.step(healthy_with_target(15 * kMs, 0.1)), Mode::init);
  EXPECT_EQ(m.step(healthy_with_target(20 * kMs, 0.1)), Mode::acquiring);
}

TEST(Mode, UnrecoverableFaultLatchesUntilCleared) {
  ModeMachine m;
  m.step(healthy_with_target(0, 0.1));
  ModeInputs bad = healthy_with_target(5 * kMs, 0.1);
  bad.unrecoverable_fault = true;
  EXPECT_EQ(m.step(bad), Mode::fault);
  ModeInputs stow = healthy_with_target(10 * kMs, 0.1);
  stow.stow_requested = true;
  EXPECT_EQ(m.step(stow), Mode::fault);  // stow cannot drive a faulted servo
  EXPECT_EQ(m.step(healthy_with_target(15 * kMs, 0.1)), Mode::fault);
  ModeInputs clear = healthy_with_target(20 * kMs, 0.1);
  clear.clear_fault = true;
  EXPECT_EQ(m.step(clear), Mode::init);
}

}  // namespace
}  // namespace pointing::control
