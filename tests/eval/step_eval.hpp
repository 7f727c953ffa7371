#pragma once
// `pointing-eval step`: a 1 rad step closed through the controller at the loop rate (200 Hz, one sample
// of computation delay, ZOH) on the paper's transfer function (no actuator limit) and on the MX-28
// model (12 V), with our controller and with the paper's gains Kp = 2, Ki = 1, Kd = 2.
#include <string>
#include <vector>

#include "daemon/control/axis_controller.hpp"
#include "tests/eval/step_metrics.hpp"

namespace pointing::eval {

struct StepCase {
  std::string plant;       // "paper_tf" | "servo"
  std::string controller;  // "ours" | "paper" | variants
  std::string note;
  StepMetrics metrics;
};

struct StepEvalConfig {
  double loop_rate_hz = 200.0;
  double step_rad = 1.0;
  double paper_tf_horizon_s = 60.0;
  double servo_horizon_s = 30.0;
  control::AzDrive servo_drive = control::AzDrive::position;  // the daemon default (README)
};

StepMetrics run_paper_tf_ours(const StepEvalConfig& cfg, std::vector<double>* trace = nullptr);
StepMetrics run_paper_tf_paper(const StepEvalConfig& cfg, std::vector<double>* trace = nullptr);
StepMetrics run_servo_ours(const StepEvalConfig& cfg, control::AzDrive drive,
                           std::vector<double>* trace = nullptr);
StepMetrics run_servo_paper(const StepEvalConfig& cfg, std::vector<double>* trace = nullptr);

// All cases, the four of the JSON first.
std::vector<StepCase> run_step_eval(const StepEvalConfig& cfg = {});

}  // namespace pointing::eval
