#include "daemon/app/rt_loop.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <future>

#include "daemon/common/mono_clock.hpp"

namespace pointing::app {

std::string lock_process_memory() {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    return fmt::format("mlockall refused: {} (raise LimitMEMLOCK)", std::strerror(errno));
  }
  return {};
}

namespace {
// Touch a stack region now so the loop never takes a page fault growing its stack.
void prefault_stack() {
  constexpr std::size_t kBytes = 256 * 1024;
  unsigned char buf[kBytes];
  for (std::size_t i = 0; i < kBytes; i += 4096) buf[i] = 0;
  asm volatile("" : : "r"(buf) : "memory");  // keep the stores: the point is the page faults
}
}  // namespace

void RtLoop::setup_thread() {
  ::pthread_setname_np(::pthread_self(), "pointingd-rt");
  std::string refusal;
  if (settings_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<unsigned>(settings_.cpu), &set);
    if (int rc = ::pthread_setaffinity_np(::pthread_self(), sizeof(set), &set); rc != 0) {
      refusal = fmt::format("cannot pin to CPU {}: {}; ", settings_.cpu, std::strerror(rc));
    }
  }
  sched_param sp{};
  sp.sched_priority = settings_.priority;
  if (int rc = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &sp); rc != 0) {
    refusal += fmt::format("SCHED_FIFO priority {} refused: {} (needs CAP_SYS_NICE or LimitRTPRIO)",
                           settings_.priority, std::strerror(rc));
    realtime_ = false;
  } else {
    realtime_ = true;
  }
  rt_refusal_ = refusal;
  prefault_stack();
}

Result<void, std::string> RtLoop::start(RtStage& stage) {
  if (running_.load()) return Unexpected{std::string("RT loop already running")};
  if (settings_.rate_hz <= 0) return Unexpected{std::string("RT loop rate must be positive")};
  stop_requested_ = false;
  std::promise<void> ready;
  auto ready_future = ready.get_future();
  try {
    thread_ = std::thread([this, &stage, &ready] {
      setup_thread();
      running_.store(true, std::memory_order_release);
      ready.set_value();
      run(stage);
      running_.store(false, std::memory_order_release);
    });
  } catch (const std::system_error& e) {
    return Unexpected{fmt::format("cannot start the RT thread: {}", e.what())};
  }
  ready_future.wait();
  return {};
}

void RtLoop::stop() noexcept {
  stop_requested_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void RtLoop::run(RtStage& stage) noexcept {
  const auto period_ns = static_cast<std::int64_t>(1e9 / settings_.rate_hz);
  // Publish roughly once a second; percentiles cost a few µs over the 2048-sample window.
  const auto publish_every = static_cast<std::uint64_t>(std::max(1.0, settings_.rate_hz));
  LoopTiming timing;
  timing.rate_hz = settings_.rate_hz;
  timing.realtime = realtime_;
  std::int64_t next_ns = mono_now_ns() + period_ns;
  std::int64_t last_wake_ns = 0;
  std::uint64_t tick = 0;
  while (!stop_requested_.load(std::memory_order_acquire)) {
    timespec ts = ns_to_timespec(next_ns);
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t wake_ns = mono_now_ns();
    TickInfo info{wake_ns, next_ns, period_ns, tick};
    const std::int64_t latency_ns = stage.tick(info);
    const std::int64_t done_ns = mono_now_ns();

    if (last_wake_ns != 0) period_.add(wake_ns - last_wake_ns);
    compute_.add(done_ns - wake_ns);
    lateness_.add(wake_ns - next_ns);
    if (latency_ns > 0) latency_.add(latency_ns);
    last_wake_ns = wake_ns;
    ++tick;
    timing.ticks = tick;
    heartbeat_.store(tick, std::memory_order_release);

    next_ns += period_ns;
    if (done_ns >= next_ns) {
      // Overrun: the tick ran past the next deadline. Skip the periods already lost instead of
      // bursting to catch up, and count them.
      const std::int64_t lost = (done_ns - next_ns) / period_ns + 1;
      ++timing.overruns;
      timing.missed_periods += static_cast<std::uint64_t>(lost);
      next_ns += lost * period_ns;
    }
    if (tick % publish_every == 0 || tick == 1) {
      timing.period = period_.summarise();
      timing.compute = compute_.summarise();
      timing.latency = latency_.summarise();
      timing.lateness = lateness_.summarise();
    }
    timing_.store(timing);  // counters every tick (a ~300-byte copy); percentiles once a second
  }
  timing.period = period_.summarise();
  timing.compute = compute_.summarise();
  timing.latency = latency_.summarise();
  timing.lateness = lateness_.summarise();
  timing_.store(timing);
}

}  // namespace pointing::app
