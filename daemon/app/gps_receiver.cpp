#include "daemon/app/gps_receiver.hpp"

#include <utility>

namespace pointing::app {

namespace gps = drivers::gps;

GpsReceiver::GpsReceiver(boost::asio::io_context& io, gps::GpsConfig config)
    : io_(io), config_(std::move(config)) {}

void GpsReceiver::start(Sink sink) {
  source_ = gps::make_gps_source(io_, config_, std::move(sink));
  source_->start();
}

void GpsReceiver::stop() {
  if (source_) source_->stop();
}

nlohmann::json GpsReceiver::status() const {
  const char* kind = config_.kind == GpsSourceKind::gpsd ? "gpsd" : "serial";
  if (!source_) return {{"source", kind}, {"state", "stopped"}};
  const auto s = source_->status();
  nlohmann::json j = {{"source", kind},
                      {"state", drivers::to_string(s.state)},
                      {"connects", s.connects},
                      {"open_failures", s.open_failures},
                      {"disconnects", s.disconnects},
                      {"silence_timeouts", s.silence_timeouts},
                      {"bytes", s.bytes},
                      {"fixes", s.fixes}};
  // What the serial stream held besides fixes: line noise, bad and cut-short sentences each counted
  // by class, so a receiver at the wrong baud or a noisy line shows which it is.
  if (config_.kind != GpsSourceKind::gpsd) {
    const auto& f = s.framer;
    j["framer"] = {{"sentences", f.sentences},       {"garbage_bytes", f.garbage_bytes},
                   {"bad_checksum", f.bad_checksum}, {"missing_checksum", f.missing_checksum},
                   {"too_long", f.too_long},         {"over_standard", f.over_standard},
                   {"bad_char", f.bad_char},         {"truncated", f.truncated}};
    j["nmea"] = {{"unknown_sentence", s.nmea.unknown_sentence}, {"bad_field", s.nmea.bad_field}};
  }
  return j;
}

}  // namespace pointing::app
