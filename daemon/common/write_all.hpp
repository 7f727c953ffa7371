#pragma once
// Writes a whole buffer to a file descriptor. write(2) may write less than asked (a pipe, a signal,
// a nearly full disk) or be interrupted before writing anything; every file the daemon keeps
// (telemetry, the state directory) must be written whole or reported, never cut short silently.
#include <unistd.h>

#include <cerrno>
#include <cstddef>

namespace pointing {

// 0 when all n bytes were written, else the errno that stopped it (EIO for a write of nothing).
inline int write_all(int fd, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (w == 0) return EIO;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return 0;
}

}  // namespace pointing
