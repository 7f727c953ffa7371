#pragma once
// The real-time thread: a fixed-rate loop on clock_nanosleep(TIMER_ABSTIME), SCHED_FIFO at the
// configured priority, optionally pinned. Where the system refuses real-time scheduling it runs
// as an ordinary thread and says so (rt_refusal()). It measures itself: period, compute time
// and overruns, published as a LoopTiming snapshot. The stage it runs must not allocate, lock,
// log or make system calls; the loop's only system calls are its clock reads and waits.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "daemon/app/loop_stats.hpp"
#include "daemon/common/result.hpp"
#include "daemon/common/seqlock.hpp"

namespace pointing::app {

struct RtLoopSettings {
  double rate_hz = 200.0;
  int priority = 80;
  int cpu = -1;
};

struct TickInfo {
  std::int64_t t_wake_ns = 0;       // when the thread woke (monotonic)
  std::int64_t t_scheduled_ns = 0;  // when it should have woken
  std::int64_t period_ns = 0;       // nominal
  std::uint64_t tick = 0;
};

// What the RT loop calls each period. Implementations are real-time safe.
class RtStage {
 public:
  virtual ~RtStage() = default;
  // Returns the sample→command latency of this tick in ns (0 if no command was issued).
  virtual std::int64_t tick(const TickInfo& info) noexcept = 0;
};

struct LoopTiming {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;  // ticks that started a whole period or more late (skipped periods)
  std::uint64_t missed_periods = 0;
  double rate_hz = 0;
  bool realtime = false;
  PercentileSummary period;
  PercentileSummary compute;
  PercentileSummary latency;
  PercentileSummary lateness;  // wake-up time minus scheduled time
};

class RtLoop {
 public:
  explicit RtLoop(RtLoopSettings settings) : settings_(settings) {}
  ~RtLoop() { stop(); }
  RtLoop(const RtLoop&) = delete;
  RtLoop& operator=(const RtLoop&) = delete;

  // Starts the thread and waits until it has set itself up. The error is only for a thread
  // that could not start at all; refused real-time scheduling is reported by rt_refusal().
  Result<void, std::string> start(RtStage& stage);
  void stop() noexcept;
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  // Advances every tick: the watchdog is stroked only while this moves.
  std::uint64_t heartbeat() const noexcept { return heartbeat_.load(std::memory_order_acquire); }
  bool timing(LoopTiming& out) const noexcept { return timing_.load(out); }
  bool realtime() const noexcept { return realtime_; }
  const std::string& rt_refusal() const noexcept { return rt_refusal_; }

 private:
  void run(RtStage& stage) noexcept;
  void setup_thread();

  RtLoopSettings settings_;
  std::thread thread_;
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> heartbeat_{0};
  Seqlock<LoopTiming> timing_;
  bool realtime_ = false;
  std::string rt_refusal_;
  WindowStats period_, compute_, latency_, lateness_;
};

// Locks the process's memory (mlockall); returns the refusal text, empty on success.
std::string lock_process_memory();

}  // namespace pointing::app
