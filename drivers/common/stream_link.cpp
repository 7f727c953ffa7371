#include "drivers/common/stream_link.hpp"

#include <chrono>

#include <boost/asio/post.hpp>

#include "daemon/common/mono_clock.hpp"

namespace pointing::drivers {

namespace asio = boost::asio;
using boost::system::error_code;

const char* to_string(StreamLinkState state) noexcept {
  switch (state) {
    case StreamLinkState::stopped:
      return "stopped";
    case StreamLinkState::connecting:
      return "connecting";
    case StreamLinkState::connected:
      return "connected";
    case StreamLinkState::backing_off:
      return "backing_off";
  }
  return "unknown";
}

StreamLink::StreamLink(asio::io_context& io, StreamLinkConfig config, StreamBytesCallback on_bytes)
    : io_(io),
      config_(std::move(config)),
      on_bytes_(std::move(on_bytes)),
      port_(io),
      socket_(io),
      retry_timer_(io),
      silence_timer_(io),
      backoff_(config_.retry_first_ns, config_.retry_max_ns) {}

StreamLink::~StreamLink() { stop(); }

void StreamLink::start() {
  if (running_) return;
  running_ = true;
  asio::post(io_, [this] { try_open(); });
}

void StreamLink::stop() {
  running_ = false;
  retry_timer_.cancel();
  silence_timer_.cancel();
  close_link();
  counters_.state = StreamLinkState::stopped;
}

void StreamLink::close_link() {
  error_code ignored;
  port_.cancel(ignored);
  port_.close(ignored);
  socket_.cancel(ignored);
  socket_.close(ignored);
}

error_code StreamLink::open_serial() {
  using base = asio::serial_port_base;
  error_code ec;
  port_.open(config_.device, ec);
  if (!ec) port_.set_option(base::baud_rate(config_.baud), ec);
  if (!ec) port_.set_option(base::character_size(8), ec);
  if (!ec) port_.set_option(base::parity(base::parity::none), ec);
  if (!ec) port_.set_option(base::stop_bits(base::stop_bits::one), ec);
  if (!ec) port_.set_option(base::flow_control(base::flow_control::none), ec);
  return ec;
}

error_code StreamLink::open_socket() {
  // A local socket connects at once or fails at once (ENOENT, ECONNREFUSED): no wait here.
  error_code ec;
  socket_.connect(asio::local::stream_protocol::endpoint(config_.device), ec);
  return ec;
}

void StreamLink::try_open() {
  if (!running_) return;
  counters_.state = StreamLinkState::connecting;
  const error_code ec = config_.transport == StreamTransport::serial ? open_serial() : open_socket();
  if (ec) {
    ++counters_.open_failures;
    counters_.last_error = ec.value();
    close_link();
    schedule_reopen();
    return;
  }
  ++counters_.connects;
  counters_.state = StreamLinkState::connected;
  got_bytes_since_arm_ = false;
  arm_silence_timer();
  read_some();
}

void StreamLink::schedule_reopen() {
  if (!running_) return;
  counters_.state = StreamLinkState::backing_off;
  silence_timer_.cancel();
  retry_timer_.expires_after(std::chrono::nanoseconds(backoff_.next_delay_ns()));
  retry_timer_.async_wait([this](const error_code& ec) {
    if (!ec) try_open();
  });
}

void StreamLink::read_some() {
  auto handler = [this](const error_code& ec, std::size_t n) { on_read(ec, n); };
  if (config_.transport == StreamTransport::serial) {
    port_.async_read_some(asio::buffer(buf_), handler);
  } else {
    socket_.async_read_some(asio::buffer(buf_), handler);
  }
}

void StreamLink::on_read(const error_code& ec, std::size_t n) {
  if (!running_ || ec == asio::error::operation_aborted) return;
  if (ec) {  // EIO when the device vanished, EOF when the PTY master or the peer closed
    ++counters_.disconnects;
    counters_.last_error = ec.value();
    close_link();
    schedule_reopen();
    return;
  }
  const std::int64_t t_ns = mono_now_ns();
  counters_.bytes += n;
  got_bytes_since_arm_ = true;
  backoff_.reset();
  if (on_bytes_) on_bytes_(std::string_view(buf_.data(), n), t_ns);
  if (running_) read_some();  // the callback may have stopped the link
}

void StreamLink::arm_silence_timer() {
  silence_timer_.expires_after(std::chrono::nanoseconds(config_.silence_timeout_ns));
  silence_timer_.async_wait([this](const error_code& ec) {
    if (ec || !running_ || counters_.state != StreamLinkState::connected) return;
    if (got_bytes_since_arm_) {
      got_bytes_since_arm_ = false;
      arm_silence_timer();
      return;
    }
    ++counters_.silence_timeouts;
    close_link();  // the pending read completes with operation_aborted and is ignored
    schedule_reopen();
  });
}

}  // namespace pointing::drivers
