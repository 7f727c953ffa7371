#pragma once
// A byte stream from a device that comes and goes: a serial port (8N1, no flow control) or a Unix
// stream socket, read with Boost.Asio async reads on the caller's io_context (never blocking it).
// The link is reopened with back-off when the device vanishes (USB unplug, EIO, EOF from a closed
// PTY or socket) or falls silent (a wedged USB adapter stays open but sends nothing). The GPS
// receiver and the star camera are both line protocols on such a link; their parsers take the
// bytes from the callback.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include <boost/asio/io_context.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/steady_timer.hpp>

#include "drivers/common/retry_backoff.hpp"

namespace pointing::drivers {

enum class StreamLinkState : std::uint8_t { stopped = 0, connecting = 1, connected = 2, backing_off = 3 };
const char* to_string(StreamLinkState state) noexcept;

enum class StreamTransport : std::uint8_t { serial, unix_socket };

struct StreamLinkConfig {
  StreamTransport transport = StreamTransport::serial;
  std::string device;    // the serial port, or the socket's path
  unsigned baud = 9600;  // serial only
  std::int64_t silence_timeout_ns = 10'000'000'000;
  std::int64_t retry_first_ns = 250'000'000;  // reopen back-off: first delay, doubling up to max
  std::int64_t retry_max_ns = 8'000'000'000;
};

// The link's state and counters, for status and telemetry.
struct StreamLinkCounters {
  StreamLinkState state = StreamLinkState::stopped;
  std::uint64_t connects = 0;          // successful opens / connections
  std::uint64_t open_failures = 0;     // device missing, connection refused
  std::uint64_t disconnects = 0;       // read errors or EOF on an open link
  std::uint64_t silence_timeouts = 0;  // link open but no bytes for silence_timeout_ns
  std::uint64_t bytes = 0;
  int last_error = 0;  // boost::system error value of the last failure
};

// Called on the io_context thread with each read's bytes and the monotonic time they arrived.
using StreamBytesCallback = std::function<void(std::string_view bytes, std::int64_t t_mono_ns)>;

class StreamLink {
 public:
  StreamLink(boost::asio::io_context& io, StreamLinkConfig config, StreamBytesCallback on_bytes);
  ~StreamLink();
  StreamLink(const StreamLink&) = delete;
  StreamLink& operator=(const StreamLink&) = delete;

  void start();  // begin opening; returns at once
  void stop();   // close and cancel timers; no callback after it returns
  const StreamLinkCounters& counters() const noexcept { return counters_; }

 private:
  void try_open();
  boost::system::error_code open_serial();
  boost::system::error_code open_socket();
  void schedule_reopen();
  void read_some();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void arm_silence_timer();
  void close_link();

  boost::asio::io_context& io_;
  StreamLinkConfig config_;
  StreamBytesCallback on_bytes_;
  boost::asio::serial_port port_;
  boost::asio::local::stream_protocol::socket socket_;
  boost::asio::steady_timer retry_timer_;
  boost::asio::steady_timer silence_timer_;
  RetryBackoff backoff_;
  StreamLinkCounters counters_;
  // One read holds up to this much: 4800 baud NMEA is 480 B/s, a star camera a line a second.
  std::array<char, 512> buf_{};
  bool running_ = false;
  bool got_bytes_since_arm_ = false;
};

}  // namespace pointing::drivers
