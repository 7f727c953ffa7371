#include "drivers/gps/serial_gps_source.hpp"

#include <boost/asio/post.hpp>

#include "daemon/common/mono_clock.hpp"

namespace pointing::drivers::gps {

namespace asio = boost::asio;
using boost::system::error_code;

SerialGpsSource::SerialGpsSource(asio::io_context& io, SerialGpsConfig config, GpsFixCallback on_fix)
    : io_(io),
      config_(std::move(config)),
      on_fix_(std::move(on_fix)),
      port_(io),
      retry_timer_(io),
      silence_timer_(io),
      backoff_(config_.backoff),
      parser_(config_.parser) {}

SerialGpsSource::~SerialGpsSource() { stop(); }

void SerialGpsSource::start() {
  if (running_) return;
  running_ = true;
  asio::post(io_, [this] { try_open(); });
}

void SerialGpsSource::stop() {
  running_ = false;
  retry_timer_.cancel();
  silence_timer_.cancel();
  close_port();
  status_.state = LinkState::stopped;
}

GpsSourceStatus SerialGpsSource::status() const {
  GpsSourceStatus s = status_;
  s.framer = parser_.framer_counters();
  s.nmea = parser_.decode_counters();
  return s;
}

void SerialGpsSource::close_port() {
  error_code ignored;
  port_.cancel(ignored);
  port_.close(ignored);
}

void SerialGpsSource::try_open() {
  if (!running_) return;
  status_.state = LinkState::connecting;
  error_code ec;
  port_.open(config_.device, ec);
  if (!ec) port_.set_option(asio::serial_port_base::baud_rate(config_.baud), ec);
  if (!ec) port_.set_option(asio::serial_port_base::character_size(8), ec);
  if (!ec) port_.set_option(asio::serial_port_base::parity(asio::serial_port_base::parity::none), ec);
  if (!ec) port_.set_option(asio::serial_port_base::stop_bits(asio::serial_port_base::stop_bits::one), ec);
  if (!ec) {
    port_.set_option(asio::serial_port_base::flow_control(asio::serial_port_base::flow_control::none), ec);
  }
  if (ec) {
    ++status_.open_failures;
    status_.last_error = ec.value();
    close_port();
    schedule_reopen();
    return;
  }
  ++status_.connects;
  status_.state = LinkState::connected;
  got_bytes_since_arm_ = false;
  arm_silence_timer();
  read_some();
}

void SerialGpsSource::schedule_reopen() {
  if (!running_) return;
  status_.state = LinkState::backing_off;
  silence_timer_.cancel();
  retry_timer_.expires_after(backoff_.next());
  retry_timer_.async_wait([this](const error_code& ec) {
    if (!ec) try_open();
  });
}

void SerialGpsSource::read_some() {
  port_.async_read_some(asio::buffer(buf_), [this](const error_code& ec, std::size_t n) {
    if (!running_ || ec == asio::error::operation_aborted) return;
    if (ec) {  // EIO when the device vanished, EOF when a PTY master closed
      ++status_.disconnects;
      status_.last_error = ec.value();
      close_port();
      schedule_reopen();
      return;
    }
    const std::int64_t t_ns = mono_now_ns();
    status_.bytes += n;
    got_bytes_since_arm_ = true;
    backoff_.reset();
    parser_.feed(std::string_view(buf_.data(), n), t_ns, [this](const GpsFix& fix) {
      ++status_.fixes;
      if (on_fix_) on_fix_(fix);
    });
    read_some();
  });
}

void SerialGpsSource::arm_silence_timer() {
  silence_timer_.expires_after(config_.silence_timeout);
  silence_timer_.async_wait([this](const error_code& ec) {
    if (ec || !running_ || status_.state != LinkState::connected) return;
    if (got_bytes_since_arm_) {
      got_bytes_since_arm_ = false;
      arm_silence_timer();
      return;
    }
    ++status_.silence_timeouts;
    close_port();  // the pending read completes with operation_aborted and is ignored
    schedule_reopen();
  });
}

}  // namespace pointing::drivers::gps
