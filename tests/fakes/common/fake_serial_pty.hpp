#pragma once
// A serial device's far end on a pseudo-terminal: the driver opens device_path() as its serial
// port, the owner (a test or the bench) writes the device's bytes. Never blocks: bytes the PTY
// cannot take (nobody reads) are counted as dropped. hang_up() closes the master (the driver sees
// EIO, as when a USB adapter is unplugged); reopen() makes a new PTY and re-points the symlink, as
// udev does when the device comes back.
#include <cstddef>
#include <string>

namespace pointing::fakes {

class FakeSerialPty {
 public:
  // symlink_path: if set, a symlink kept pointing at the current PTY slave (a stable name across
  // reopen(), as udev gives). Throws std::system_error when no PTY can be opened (a test tool:
  // exceptions at start-up).
  explicit FakeSerialPty(std::string symlink_path = {});
  ~FakeSerialPty();
  FakeSerialPty(const FakeSerialPty&) = delete;
  FakeSerialPty& operator=(const FakeSerialPty&) = delete;

  // The path a driver opens: the symlink if configured, else the slave ("/dev/pts/N").
  std::string device_path() const { return symlink_path_.empty() ? slave_path_ : symlink_path_; }
  const std::string& slave_path() const { return slave_path_; }

  bool write(const std::string& bytes);  // false when not all of it went (or hung up)
  void hang_up();
  void reopen();
  bool is_open() const { return master_fd_ >= 0; }

  std::size_t written_bytes() const { return written_; }
  std::size_t dropped_bytes() const { return dropped_; }

 private:
  void open_pty();

  std::string symlink_path_;
  int master_fd_ = -1;
  int slave_fd_ = -1;  // held open so the line discipline survives the driver closing its fd
  std::string slave_path_;
  std::size_t written_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace pointing::fakes
