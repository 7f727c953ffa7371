#pragma once
// Naming, listing and pruning of the log directory. Files are <prefix>_<run:06>_<part:04>.ptlm:
// the run number is one more than the highest found at start, so "oldest" is decided by name and
// needs no trustworthy clock (a Pi has no RTC; UTC may be unknown until the first GPS fix).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pointing::telemetry {

struct LogFileEntry {
  std::string path;
  std::uint32_t run = 0;
  std::uint32_t part = 0;
  std::uint64_t size_bytes = 0;
};

std::string log_file_name(const std::string& prefix, std::uint32_t run, std::uint32_t part);
// Parses a name made by log_file_name; nullopt for anything else.
std::optional<LogFileEntry> parse_log_file_name(const std::string& prefix, const std::string& name);

// Log files in dir, oldest first. Empty (and errno_out set) if dir cannot be read.
std::vector<LogFileEntry> list_log_files(const std::string& dir, const std::string& prefix, int& errno_out);

// Free bytes for an unprivileged writer (statvfs f_bavail * f_frsize); nullopt + errno on failure.
std::optional<std::uint64_t> free_space_bytes(const std::string& dir, int& errno_out);

}  // namespace pointing::telemetry
