#include "daemon/app/state_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "daemon/common/write_all.hpp"

namespace pointing::app {
namespace {

std::string errno_text(const std::string& what, int err) { return what + ": " + std::strerror(err); }

// Writes all of text to a new file at path and fsyncs it. Empty, or what failed.
std::string write_synced(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return errno_text("cannot write " + path, errno);
  if (const int err = write_all(fd, text.data(), text.size()); err != 0) {
    ::close(fd);
    return errno_text("cannot write " + path, err);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return errno_text("cannot sync " + path, err);
  }
  if (::close(fd) != 0) return errno_text("cannot close " + path, errno);
  return {};
}

}  // namespace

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
  if (ec) return "cannot make " + state_dir + ": " + ec.message();
  const std::string tmp = path + ".tmp";
  if (std::string err = write_synced(tmp, text); !err.empty()) {
    std::remove(tmp.c_str());
    return err;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    return errno_text("cannot store " + path, err);
  }
  // The rename is durable only once the directory's entry is on the card.
  const int dir_fd = ::open(state_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return {};
}

}  // namespace pointing::app
