#include "daemon/app/state_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pointing::app {

std::optional<std::string> read_state_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string store_state_file(const std::string& state_dir, const std::string& path, const std::string& text) {
  std::error_code ec;
  std::filesystem::create_directories(state_dir, ec);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << text;
    if (!out) return "cannot write " + tmp;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    return "cannot store " + path + ": " + std::strerror(errno);
  return {};
}

}  // namespace pointing::app
