#include "daemon/app/pipeline.hpp"

#include <cstring>

namespace pointing::app {

std::int64_t Pipeline::tick(const TickInfo& info) noexcept {
  snap_.t_mono_ns = info.t_wake_ns;
  snap_.tick = info.tick;
  OperatorCommand cmd;
  while (q_.commands.pop(cmd)) ++snap_.operator_commands;
  ImuSample imu;
  while (q_.imu.pop(imu)) ++snap_.imu_samples;
  MagSample mag;
  while (q_.mag.pop(mag)) ++snap_.mag_samples;
  GpsFix fix;
  while (q_.gps.pop(fix)) ++snap_.gps_fixes;
  AzServoState az;
  while (q_.az_state.pop(az)) ++snap_.servo_states;
  published_.store(snap_);
  return 0;
}

}  // namespace pointing::app
