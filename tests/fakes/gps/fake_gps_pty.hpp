#pragma once
// A GPS receiver on a pseudo-terminal: the driver opens device_path() as its serial port, the
// owner (test or bench) calls emit() once per simulated second. hang_up() closes the master
// (the driver sees EIO, as when a USB receiver is unplugged); reopen() makes a new PTY and
// re-points the symlink, as udev does when the receiver comes back.
#include <cstddef>
#include <cstdint>
#include <string>

#include "tests/fakes/gps/nmea_emitter.hpp"

namespace pointing::fakes::gps {

struct FakeGpsPtyConfig {
  NmeaEmitterConfig emitter;
  // If set, a symlink kept pointing at the current PTY slave (stable name across reopen()).
  std::string symlink_path;
};

class FakeGpsPty {
 public:
  // Throws std::system_error when no PTY can be opened (test tool: exceptions at start-up).
  explicit FakeGpsPty(FakeGpsPtyConfig config = {});
  ~FakeGpsPty();
  FakeGpsPty(const FakeGpsPty&) = delete;
  FakeGpsPty& operator=(const FakeGpsPty&) = delete;

  // The path a driver opens: the symlink if configured, else the slave ("/dev/pts/N").
  std::string device_path() const;
  const std::string& slave_path() const { return slave_path_; }

  // Write one burst. Never blocks: bytes the PTY cannot take are counted in dropped_bytes().
  bool emit(const FakeGpsState& state);
  // Write raw bytes (garbage, fragments) the same way.
  bool write_raw(const std::string& bytes);

  void hang_up();
  void reopen();
  bool is_open() const { return master_fd_ >= 0; }

  std::size_t written_bytes() const { return written_; }
  std::size_t dropped_bytes() const { return dropped_; }
  const NmeaEmitter& emitter() const { return emitter_; }

 private:
  void open_pty();

  FakeGpsPtyConfig config_;
  NmeaEmitter emitter_;
  int master_fd_ = -1;
  int slave_fd_ = -1;  // held open so the line discipline survives the driver closing its fd
  std::string slave_path_;
  std::size_t written_ = 0;
  std::size_t dropped_ = 0;
};

}  // namespace pointing::fakes::gps
