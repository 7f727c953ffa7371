// control_bench: one PointingController::step (ours, tracking a moving target on a rotating base).
#include <benchmark/benchmark.h>

#include <cmath>

#include "daemon/control/pointing_controller.hpp"

namespace {

void BM_PointingControllerStep(benchmark::State& state) {
  pointing::control::PointingControllerConfig cfg;
  cfg.baseline = static_cast<pointing::control::Baseline>(state.range(0));
  pointing::control::PointingController controller(cfg);
  pointing::control::ControlInputs in;
  in.attitude.valid = true;
  in.attitude.q_elev_to_ned =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.1, -0.7, 0.2).normalized()));
  in.attitude.gyro_elev_rps = {0.01, -0.02, 0.3};
  in.target.valid = true;
  in.target.azel = {1.0, 0.6};
  in.target.sky_rates_rps = {1e-4, 2e-5};
  std::int64_t t = 0;
  for (auto _ : state) {
    t += 5000000;
    in.t_mono_ns = t;
    in.az_servo.joint_rad += 1e-4;
    benchmark::DoNotOptimize(controller.step(in));
  }
}
BENCHMARK(BM_PointingControllerStep)->Arg(0)->Arg(1)->ArgNames({"paper"});

}  // namespace
