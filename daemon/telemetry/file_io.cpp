#include "daemon/telemetry/file_io.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>

#include "daemon/common/write_all.hpp"

namespace pointing::telemetry {

int PosixLogFileIo::create(const std::string& path, int& fd_out) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  fd_out = fd;
  return 0;
}

int PosixLogFileIo::write_all(int fd, const void* data, std::size_t n) {
  return pointing::write_all(fd, data, n);
}

int PosixLogFileIo::datasync(int fd) { return ::fdatasync(fd) == 0 ? 0 : errno; }

int PosixLogFileIo::close(int fd) { return ::close(fd) == 0 ? 0 : errno; }

int PosixLogFileIo::sync_dir(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int rc = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return rc;
}

}  // namespace pointing::telemetry
