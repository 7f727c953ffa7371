#pragma once
// Files in the daemon's state directory (calibrations): read whole, and stored write-then-rename so a
// power cut leaves the old file or the new one, never half. I/O thread only (they allocate and block).
#include <optional>
#include <string>

namespace pointing::app {

// The file's text, or nullopt when it cannot be opened.
std::optional<std::string> read_state_file(const std::string& path);
// Creates state_dir if needed, writes and fsyncs path + ".tmp", renames it over path and fsyncs
// the directory. Empty on success, else what failed (naming the file and the error).
std::string store_state_file(const std::string& state_dir, const std::string& path, const std::string& text);

}  // namespace pointing::app
