#include "drivers/gps/serial_gps_source.hpp"

#include <chrono>

namespace pointing::drivers::gps {
namespace {

StreamLinkConfig link_config(const SerialGpsConfig& c) {
  using std::chrono::nanoseconds;
  StreamLinkConfig l;
  l.transport = StreamTransport::serial;
  l.device = c.device;
  l.baud = c.baud;
  l.silence_timeout_ns = nanoseconds(c.silence_timeout).count();
  l.retry_first_ns = nanoseconds(c.backoff.initial).count();
  l.retry_max_ns = nanoseconds(c.backoff.max).count();
  return l;
}

}  // namespace

SerialGpsSource::SerialGpsSource(boost::asio::io_context& io, SerialGpsConfig config, GpsFixCallback on_fix)
    : on_fix_(std::move(on_fix)),
      parser_(config.parser),
      link_(io, link_config(config), [this](std::string_view b, std::int64_t t) { on_bytes(b, t); }) {}

GpsSourceStatus SerialGpsSource::status() const {
  GpsSourceStatus s;
  static_cast<StreamLinkCounters&>(s) = link_.counters();
  s.fixes = fixes_;
  s.framer = parser_.framer_counters();
  s.nmea = parser_.decode_counters();
  return s;
}

void SerialGpsSource::on_bytes(std::string_view bytes, std::int64_t t_mono_ns) {
  parser_.feed(bytes, t_mono_ns, [this](const GpsFix& fix) {
    ++fixes_;
    if (on_fix_) on_fix_(fix);
  });
}

}  // namespace pointing::drivers::gps
