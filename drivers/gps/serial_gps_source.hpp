#pragma once
// NMEA receiver on a serial port (SiRF StarIII default 4800 8N1, docs/HARDWARE.md §8.1): the bytes
// from a StreamLink (reopened with back-off when the port vanishes or falls silent) through the
// NMEA parser.
#include "drivers/common/stream_link.hpp"
#include "drivers/gps/gps_source.hpp"

namespace pointing::drivers::gps {

class SerialGpsSource final : public GpsSource {
 public:
  SerialGpsSource(boost::asio::io_context& io, SerialGpsConfig config, GpsFixCallback on_fix);
  void start() override { link_.start(); }
  void stop() override { link_.stop(); }
  GpsSourceStatus status() const override;

 private:
  void on_bytes(std::string_view bytes, std::int64_t t_mono_ns);

  GpsFixCallback on_fix_;
  NmeaParser parser_;
  std::uint64_t fixes_ = 0;
  StreamLink link_;  // last: its callback uses the members above
};

}  // namespace pointing::drivers::gps
