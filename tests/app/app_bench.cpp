// One RT loop iteration (issue 2: "measures one RT loop iteration"): the pipeline's tick with a
// realistic inbox (one IMU sample, a magnetometer sample every 3rd tick).
#include <benchmark/benchmark.h>

#include "daemon/app/pipeline.hpp"

namespace pointing::app {
namespace {

void BM_PipelineTick(benchmark::State& state) {
  auto queues = std::make_unique<PipelineQueues>();
  config::DaemonConfig config;
  Pipeline pipeline(*queues, config, nullptr, nullptr);
  TickInfo info{0, 0, 5'000'000, 0};
  ImuSample imu{};
  MagSample mag{};
  for (auto _ : state) {
    queues->imu.push(imu);
    if (info.tick % 3 == 0) queues->mag.push(mag);
    info.t_wake_ns += 5'000'000;
    benchmark::DoNotOptimize(pipeline.tick(info));
    ++info.tick;
  }
}
BENCHMARK(BM_PipelineTick);

}  // namespace
}  // namespace pointing::app
