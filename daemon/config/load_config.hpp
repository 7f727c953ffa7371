#pragma once
#include <string>
#include <vector>

#include "daemon/common/result.hpp"
#include "daemon/config/daemon_config.hpp"

namespace pointing::config {

// Reads and validates FILE. On failure the error text lists every problem, one per line, each
// naming file:line:column, the key and what is allowed.
Result<DaemonConfig, std::string> load_config(const std::string& path);
// FILES[0] is the base; each later file overlays it (see config::Document).
Result<DaemonConfig, std::string> load_config(const std::vector<std::string>& paths);

}  // namespace pointing::config
