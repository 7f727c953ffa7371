#pragma once
// The star camera's link: its serial port or its solver's Unix stream socket (a StreamLink, reopened
// with back-off when the device vanishes or falls silent), parsed line by line. Reports go to the
// callback on the io_context's thread.
#include <cstdint>
#include <string_view>

#include <boost/asio/io_context.hpp>

#include "drivers/common/stream_link.hpp"
#include "drivers/starcam/starcam_config.hpp"
#include "drivers/starcam/starcam_parser.hpp"

namespace pointing::drivers::starcam {

using StarcamLinkState = StreamLinkState;

struct StarcamLinkStatus : StreamLinkCounters {
  StarcamCounters parser{};
};

class StarcamSource {
 public:
  StarcamSource(boost::asio::io_context& io, const StarcamLinkConfig& config, StarcamCallback on_report);

  void start() { link_.start(); }  // begin opening; returns at once
  void stop() { link_.stop(); }    // close and cancel timers; no callback after it returns
  StarcamLinkStatus status() const;
  std::string_view last_parse_error() const { return parser_.last_error(); }

 private:
  StarcamCallback on_report_;
  StarcamParser parser_;
  StreamLink link_;  // last: its callback uses the members above
};

}  // namespace pointing::drivers::starcam
