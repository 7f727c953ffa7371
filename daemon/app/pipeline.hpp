#pragma once
// The RT loop's work each tick: drain the inbox (samples and operator commands), run the stages
// that exist, hand commands to the outbox, publish the snapshot. Real-time safe: no allocation,
// no locks, no logging, no system calls.
#include <atomic>

#include "daemon/app/operator_command.hpp"
#include "daemon/app/pipeline_snapshot.hpp"
#include "daemon/app/rt_loop.hpp"
#include "daemon/common/seqlock.hpp"
#include "daemon/common/spsc_queue.hpp"
#include "drivers/common/samples.hpp"

namespace pointing::app {

struct PipelineQueues {
  SpscQueue<OperatorCommand, 16> commands;
  SpscQueue<ImuSample, 256> imu;
  SpscQueue<MagSample, 64> mag;
  SpscQueue<GpsFix, 8> gps;
  SpscQueue<AzServoState, 32> az_state;
  SpscQueue<AzServoCommand, 32> az_commands;
  SpscQueue<ElServoCommand, 32> el_commands;
};

class Pipeline : public RtStage {
 public:
  explicit Pipeline(PipelineQueues& queues) : q_(queues) {}
  std::int64_t tick(const TickInfo& info) noexcept override;
  bool snapshot(PipelineSnapshot& out) const noexcept { return published_.load(out); }

 private:
  PipelineQueues& q_;
  PipelineSnapshot snap_;
  Seqlock<PipelineSnapshot> published_;
};

}  // namespace pointing::app
