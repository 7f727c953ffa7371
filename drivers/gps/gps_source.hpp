#pragma once
// A GPS source delivers GpsFix reports from its io_context thread. Two implementations, picked
// by GpsConfig::kind: SerialGpsSource (NMEA straight from the receiver) and GpsdClient (gpsd's
// JSON). Neither blocks the I/O thread: all I/O is asynchronous, reconnects wait on timers.
#include <cstdint>
#include <functional>
#include <memory>

#include <boost/asio/io_context.hpp>

#include "drivers/common/samples.hpp"
#include "drivers/common/stream_link.hpp"
#include "drivers/gps/gps_config.hpp"
#include "drivers/gps/gpsd_tpv.hpp"
#include "drivers/gps/nmea_parser.hpp"

namespace pointing::drivers::gps {

// Called on the io_context thread for every report; keep it short (push to an SPSC queue).
using GpsFixCallback = std::function<void(const GpsFix&)>;

using LinkState = StreamLinkState;

// Status and per-class counters for telemetry: the link's, then the decoder's. Read on the
// io_context thread (post to it).
struct GpsSourceStatus : StreamLinkCounters {
  std::uint64_t fixes = 0;
  NmeaFramerCounters framer{};  // serial source only
  NmeaDecodeCounters nmea{};    // serial source only
  GpsdDecodeCounters gpsd{};    // gpsd client only
};

class GpsSource {
 public:
  virtual ~GpsSource() = default;
  virtual void start() = 0;  // begin connecting; returns at once
  virtual void stop() = 0;   // close and cancel timers; no callback after it returns
  virtual GpsSourceStatus status() const = 0;
};

// The source picked by config.kind.
std::unique_ptr<GpsSource> make_gps_source(boost::asio::io_context& io, const GpsConfig& config,
                                           GpsFixCallback on_fix);

}  // namespace pointing::drivers::gps
