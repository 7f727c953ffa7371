#pragma once
#include <string>

#include "daemon/common/result.hpp"
#include "daemon/config/daemon_config.hpp"

namespace pointing::config {

// Reads and validates FILE. On failure the error text lists every problem, one per line, each
// naming file:line:column, the key and what is allowed.
Result<DaemonConfig, std::string> load_config(const std::string& path);

}  // namespace pointing::config
