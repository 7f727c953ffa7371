#pragma once
// Star camera link configuration (plain struct; daemon/config fills it from [star_camera]).
#include <cstdint>
#include <string>

#include "drivers/common/stream_link.hpp"

namespace pointing::drivers::starcam {

using StarcamTransport = StreamTransport;

struct StarcamLinkConfig {
  StarcamTransport transport = StarcamTransport::serial;
  // The camera's serial port, or the Unix stream socket its solver serves.
  std::string device = "/dev/ttyUSB1";
  unsigned baud = 115200;  // serial only, 8N1
  // No byte for this long: the link is closed and reopened (a wedged USB adapter stays open but
  // silent). A camera reports every exposure, solved or not, so 10 s is many missed reports.
  double silence_timeout_s = 10.0;
  double retry_first_s = 0.25;  // reopen back-off: first delay, doubling up to retry_max_s
  double retry_max_s = 8.0;
};

}  // namespace pointing::drivers::starcam
