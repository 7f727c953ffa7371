#include "daemon/app/star_camera.hpp"

#include <utility>

namespace pointing::app {

namespace starcam = drivers::starcam;

StarCamera::StarCamera(boost::asio::io_context& io, starcam::StarcamLinkConfig config)
    : io_(io), config_(std::move(config)) {}

void StarCamera::start(Sink sink) {
  source_ = std::make_unique<starcam::StarcamSource>(io_, config_, std::move(sink));
  source_->start();
}

void StarCamera::stop() {
  if (source_) source_->stop();
}

nlohmann::json StarCamera::status() const {
  const char* transport = config_.transport == starcam::StarcamTransport::serial ? "serial" : "unix";
  if (!source_) return {{"transport", transport}, {"device", config_.device}, {"state", "stopped"}};
  const auto s = source_->status();
  const auto& p = s.parser;
  const std::string_view last = source_->last_parse_error();
  return {{"transport", transport},
          {"device", config_.device},
          {"state", drivers::to_string(s.state)},
          {"connects", s.connects},
          {"open_failures", s.open_failures},
          {"disconnects", s.disconnects},
          {"silence_timeouts", s.silence_timeouts},
          {"bytes", s.bytes},
          {"lines",
           {{"solutions", p.solutions},
            {"no_solutions", p.no_solutions},
            {"garbage_bytes", p.garbage_bytes},
            {"too_long", p.too_long},
            {"bad_char", p.bad_char},
            {"truncated", p.truncated},
            {"bad_checksum", p.bad_checksum},
            {"unknown_sentence", p.unknown_sentence},
            {"bad_field", p.bad_field}}},
          {"last_parse_error", last.empty() ? nlohmann::json() : nlohmann::json(std::string(last))}};
}

}  // namespace pointing::app
