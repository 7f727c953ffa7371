#pragma once
// Reading the gpsd captures copied into tests/data/gps (see its README.md).
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace pointing::drivers::gps::test {

inline std::string data_dir() {
  const char* src = std::getenv("POINTING_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/tests/data/gps/";
}

// Whole file, or empty when it cannot be read.
inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A capture without its '#' provenance header lines (gpsfake skips them too).
inline std::string capture_payload(const std::string& log) {
  std::string out;
  std::size_t pos = 0;
  while (pos < log.size()) {
    std::size_t end = log.find('\n', pos);
    end = end == std::string::npos ? log.size() : end + 1;
    if (log[pos] != '#') out.append(log, pos, end - pos);
    pos = end;
  }
  return out;
}

}  // namespace pointing::drivers::gps::test
