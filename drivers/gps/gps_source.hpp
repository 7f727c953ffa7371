#pragma once
// A GPS source delivers GpsFix reports from its io_context thread. Two implementations, picked
// by GpsConfig::kind: SerialGpsSource (NMEA straight from the receiver) and GpsdClient (gpsd's
// JSON). Neither blocks the I/O thread: all I/O is asynchronous, reconnects wait on timers.
#include <cstdint>
#include <functional>
#include <memory>

#include <boost/asio/io_context.hpp>

#include "drivers/common/samples.hpp"
#include "drivers/gps/gps_config.hpp"
#include "drivers/gps/gpsd_tpv.hpp"
#include "drivers/gps/nmea_parser.hpp"

namespace pointing::drivers::gps {

// Called on the io_context thread for every report; keep it short (push to an SPSC queue).
using GpsFixCallback = std::function<void(const GpsFix&)>;

enum class LinkState : std::uint8_t { stopped = 0, connecting = 1, connected = 2, backing_off = 3 };

// Status and per-class counters for telemetry. Read on the io_context thread (post to it).
struct GpsSourceStatus {
  LinkState state = LinkState::stopped;
  std::uint64_t connects = 0;          // successful opens / connections
  std::uint64_t open_failures = 0;     // device missing, connection refused
  std::uint64_t disconnects = 0;       // read errors or EOF on an open link
  std::uint64_t silence_timeouts = 0;  // link open but no bytes for silence_timeout
  std::uint64_t bytes = 0;
  std::uint64_t fixes = 0;
  int last_error = 0;           // boost::system error value of the last failure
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
