#pragma once
// The daemon's whole configuration as typed structs: one TOML file, parsed and validated up
// front (load_config.cpp). Defaults here are the Raspberry Pi payload's; config/pointingd.toml
// spells them out. Module-specific sections hold the modules' own plain config structs.
#include <optional>
#include <string>
#include <vector>

namespace pointing::config {

enum class Algorithms { ours, paper };

struct DaemonSettings {
  double loop_rate_hz = 200.0;  // RT loop; CONTROL.md §3: >= 200 Hz for an MX-28-class crossover
  int rt_priority = 80;         // SCHED_FIFO priority (1..99); above PREEMPT_RT's IRQ threads (50)
  int rt_cpu = -1;              // pin the RT thread to this CPU (-1: no pinning)
  bool lock_memory = true;      // mlockall(MCL_CURRENT|MCL_FUTURE)
  Algorithms algorithms = Algorithms::ours;  // "paper" flies the paper's algorithms (baseline)
  std::string socket_path = "/run/pointingd/status.sock";
  unsigned socket_mode = 0660;
  int max_clients = 8;
  double client_idle_timeout_s = 30.0;
  std::string log_dir = "/var/log/pointingd";
  std::string state_dir = "/var/lib/pointingd";
  double shutdown_timeout_s = 1.0;
};

struct DaemonConfig {
  std::string source_file;
  DaemonSettings daemon;
};

}  // namespace pointing::config
