// telemetry_bench: what the logger costs and sustains.
//  - BM_Push: the RT thread's log() call (ns per record) while the logger drains.
//  - BM_WriterThroughput: records/s the logger thread sustains to disk with its fdatasync cadence
//    (default 500 ms) and with an fdatasync after every 4 KiB chunk (ArduPilot's SD strategy).
//  - BM_BytesPerRecord: on-disk bytes per record of each kind (payload + 14 B frame).
//  - BM_LoggerCpuAt200Hz: logger-thread CPU share for a 200 Hz loop (tick + IMU every tick,
//    magnetometer + servo every 4th, GPS every 200th), over 3 s.
// Set TELEMETRY_BENCH_DIR to put the files on the device under test (e.g. the SD card).
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <spdlog/spdlog.h>
#include <filesystem>
#include <thread>

#include "daemon/common/mono_clock.hpp"
#include "daemon/telemetry/format.hpp"
#include "daemon/telemetry/logger.hpp"
#include "daemon/telemetry/schema.hpp"

namespace tlm = pointing::telemetry;

namespace {

std::string bench_dir(const char* name) {
  const char* base = std::getenv("TELEMETRY_BENCH_DIR");
  const auto dir =
      std::filesystem::path(base != nullptr ? base : std::filesystem::temp_directory_path().string()) /
      (std::string("telemetry_bench_") + name);
  std::filesystem::remove_all(dir);
  return dir.string();
}

tlm::TelemetryLoggerConfig config(const std::string& dir) {
  spdlog::set_level(spdlog::level::err);  // dropout notices would drown the table
  tlm::TelemetryLoggerConfig c;
  c.dir = dir;
  c.free_space_floor_bytes = 16 << 20;
  c.total_cap_bytes = 256 << 20;
  return c;
}

void BM_Push(benchmark::State& state) {
  const auto dir = bench_dir("push");
  tlm::TelemetryLogger logger(config(dir));
  if (!logger.start()) state.SkipWithError("start failed");
  tlm::TickRecord t{};
  std::uint64_t n = 0;
  for (auto _ : state) {
    t.tick = n;
    benchmark::DoNotOptimize(logger.log(t));
    if (++n % 1024 == 0) {  // keep the queue from filling, so every push is a real enqueue
      state.PauseTiming();
      // The logger's write buffer holds < 16 KiB (~115 ticks); beyond that the lag is queue depth.
      while (logger.stats().records_written + 512 < logger.stats().records_pushed) std::this_thread::yield();
      state.ResumeTiming();
    }
  }
  logger.stop();
  state.counters["dropped"] = static_cast<double>(logger.stats().records_dropped);
  std::filesystem::remove_all(dir);
}
// Fixed iterations: each 1024 pushes wait (untimed) for the logger to drain, ~one 10 ms poll.
BENCHMARK(BM_Push)->Iterations(200000);

void BM_WriterThroughput(benchmark::State& state) {
  const auto dir = bench_dir("throughput");
  auto c = config(dir);
  c.write_chunk_bytes = 4096;
  if (state.range(0) == 1) {
    c.fsync_period = std::chrono::milliseconds(1);  // sync after (about) every drained chunk
    c.poll_period = std::chrono::milliseconds(1);
  }
  double written = 0;
  double seconds = 0;
  std::uint64_t syncs = 0;
  for (auto _ : state) {
    tlm::TelemetryLogger logger(c);
    if (!logger.start()) state.SkipWithError("start failed");
    tlm::TickRecord t{};
    const std::int64_t t0 = pointing::mono_now_ns();
    while (pointing::mono_now_ns() - t0 < 1'000'000'000) {
      if (!logger.log(t)) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const auto s = logger.stats();
    written += static_cast<double>(s.records_written);
    syncs += s.syncs;
    seconds += pointing::ns_to_s(pointing::mono_now_ns() - t0);
    logger.stop();
  }
  state.counters["records_per_s"] = written / seconds;
  state.counters["MB_per_s"] = written * (sizeof(tlm::TickRecord) + tlm::kFrameOverhead) / seconds / 1e6;
  state.counters["syncs_per_s"] = static_cast<double>(syncs) / seconds;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_WriterThroughput)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_BytesPerRecord(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(tlm::builtin_schema().size());
  for (const auto& k : tlm::builtin_schema())
    state.counters[k.name + "_B"] = static_cast<double>(k.record_size + tlm::kFrameOverhead);
  state.counters["queue_slot_B"] = sizeof(tlm::TelemetryRecord);
}
BENCHMARK(BM_BytesPerRecord)->Iterations(1);

void BM_LoggerCpuAt200Hz(benchmark::State& state) {
  const auto dir = bench_dir("cpu");
  double share = 0;
  double bytes_per_s = 0;
  for (auto _ : state) {
    tlm::TelemetryLogger logger(config(dir));
    if (!logger.start()) state.SkipWithError("start failed");
    const std::int64_t period_ns = 5'000'000;
    const std::int64_t t0 = pointing::mono_now_ns();
    std::int64_t next = t0;
    for (std::uint64_t tick = 0; tick < 600; ++tick) {  // 3 s
      next += period_ns;
      const timespec ts = pointing::ns_to_timespec(next);
      ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      tlm::TickRecord t{};
      t.tick = tick;
      logger.log(t);
      logger.log(tlm::make_imu_record(pointing::ImuSample{}, {}));
      if (tick % 4 == 0) {
        logger.log(tlm::make_mag_record(pointing::MagSample{}, {}));
        logger.log(tlm::make_servo_record(pointing::AzServoState{}, {}));
      }
      if (tick % 200 == 0) logger.log(tlm::make_gps_record(pointing::GpsFix{}, {}));
    }
    const double wall = pointing::ns_to_s(pointing::mono_now_ns() - t0);
    logger.stop();
    const auto s = logger.stats();
    share = pointing::ns_to_s(s.logger_cpu_ns) / wall;
    bytes_per_s = static_cast<double>(s.bytes_written) / wall;
  }
  state.counters["logger_cpu_pct"] = 100.0 * share;
  state.counters["disk_kB_per_s"] = bytes_per_s / 1e3;
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_LoggerCpuAt200Hz)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
