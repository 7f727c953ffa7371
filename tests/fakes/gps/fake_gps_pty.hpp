#pragma once
// A GPS receiver on a pseudo-terminal: the driver opens device_path() as its serial port, the
// owner (test or bench) calls emit() once per simulated second. hang_up() closes the master
// (the driver sees EIO, as when a USB receiver is unplugged); reopen() makes a new PTY and
// re-points the symlink, as udev does when the receiver comes back.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "tests/fakes/common/fake_serial_pty.hpp"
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
  explicit FakeGpsPty(FakeGpsPtyConfig config = {})
      : emitter_(config.emitter), pty_(std::move(config.symlink_path)) {}

  // The path a driver opens: the symlink if configured, else the slave ("/dev/pts/N").
  std::string device_path() const { return pty_.device_path(); }
  const std::string& slave_path() const { return pty_.slave_path(); }

  // Write one burst. Never blocks: bytes the PTY cannot take are counted in dropped_bytes().
  bool emit(const FakeGpsState& state) { return pty_.write(emitter_.burst(state)); }
  // Write raw bytes (garbage, fragments) the same way.
  bool write_raw(const std::string& bytes) { return pty_.write(bytes); }

  void hang_up() { pty_.hang_up(); }
  void reopen() { pty_.reopen(); }
  bool is_open() const { return pty_.is_open(); }

  std::size_t written_bytes() const { return pty_.written_bytes(); }
  std::size_t dropped_bytes() const { return pty_.dropped_bytes(); }
  const NmeaEmitter& emitter() const { return emitter_; }

 private:
  NmeaEmitter emitter_;
  FakeSerialPty pty_;
};

}  // namespace pointing::fakes::gps
