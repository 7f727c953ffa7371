#include "drivers/gps/gpsd_client.hpp"

#include <istream>
#include <string>

#include <boost/asio/connect.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>

#include "daemon/common/mono_clock.hpp"

namespace pointing::drivers::gps {

namespace asio = boost::asio;
using asio::ip::tcp;
using boost::system::error_code;

GpsdClient::GpsdClient(asio::io_context& io, GpsdClientConfig config, GpsFixCallback on_fix)
    : io_(io),
      config_(std::move(config)),
      on_fix_(std::move(on_fix)),
      resolver_(io),
      socket_(io),
      retry_timer_(io),
      silence_timer_(io),
      rx_(config_.max_line_bytes),
      backoff_(config_.backoff) {}

GpsdClient::~GpsdClient() { stop(); }

void GpsdClient::start() {
  if (running_) return;
  running_ = true;
  asio::post(io_, [this] { connect(); });
}

void GpsdClient::stop() {
  running_ = false;
  ++generation_;
  resolver_.cancel();
  retry_timer_.cancel();
  silence_timer_.cancel();
  close_socket();
  status_.state = LinkState::stopped;
}

GpsSourceStatus GpsdClient::status() const {
  GpsSourceStatus s = status_;
  s.gpsd = decoder_.counters();
  return s;
}

void GpsdClient::close_socket() {
  error_code ignored;
  socket_.shutdown(tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
}

void GpsdClient::connect() {
  if (!running_) return;
  status_.state = LinkState::connecting;
  const std::uint64_t gen = ++generation_;
  resolver_.async_resolve(
      config_.host, std::to_string(config_.port),
      [this, gen](const error_code& ec, const tcp::resolver::results_type& endpoints) {
        if (gen != generation_ || !running_) return;
        if (ec) return on_failure(ec, false);
        asio::async_connect(socket_, endpoints, [this, gen](const error_code& cec, const tcp::endpoint&) {
          if (gen != generation_ || !running_) return;
          if (cec) return on_failure(cec, false);
          ++status_.connects;
          status_.state = LinkState::connected;
          rx_.consume(rx_.size());
          asio::async_write(socket_, asio::buffer(kGpsdWatchCommand.data(), kGpsdWatchCommand.size()),
                            [this, gen](const error_code& wec, std::size_t) {
                              if (gen != generation_ || !running_) return;
                              if (wec) on_failure(wec, true);
                            });
          got_bytes_since_arm_ = false;
          arm_silence_timer();
          read_line();
        });
      });
}

void GpsdClient::on_failure(const error_code& ec, bool was_connected) {
  if (!running_) return;
  ++generation_;  // every handler of the old link now ignores itself
  status_.last_error = ec.value();
  if (was_connected) {
    ++status_.disconnects;
  } else {
    ++status_.open_failures;
  }
  close_socket();
  silence_timer_.cancel();
  status_.state = LinkState::backing_off;
  retry_timer_.expires_after(backoff_.next());
  retry_timer_.async_wait([this](const error_code& tec) {
    if (!tec) connect();
  });
}

void GpsdClient::read_line() {
  const std::uint64_t gen = generation_;
  asio::async_read_until(socket_, rx_, '\n', [this, gen](const error_code& ec, std::size_t n) {
    if (gen != generation_ || !running_) return;
    if (ec) return on_failure(ec, true);  // EOF, reset, or a line beyond max_line_bytes
    const std::int64_t t_ns = mono_now_ns();
    status_.bytes += n;
    got_bytes_since_arm_ = true;
    backoff_.reset();
    std::string line(asio::buffers_begin(rx_.data()), asio::buffers_begin(rx_.data()) + static_cast<long>(n));
    rx_.consume(n);
    if (auto fix = decoder_.decode(line, t_ns)) {
      ++status_.fixes;
      if (on_fix_) on_fix_(*fix);
    }
    read_line();
  });
}

void GpsdClient::arm_silence_timer() {
  const std::uint64_t gen = generation_;
  silence_timer_.expires_after(config_.silence_timeout);
  silence_timer_.async_wait([this, gen](const error_code& ec) {
    if (ec || gen != generation_ || !running_) return;
    if (got_bytes_since_arm_) {
      got_bytes_since_arm_ = false;
      arm_silence_timer();
      return;
    }
    ++status_.silence_timeouts;
    on_failure(asio::error::timed_out, true);
  });
}

}  // namespace pointing::drivers::gps
