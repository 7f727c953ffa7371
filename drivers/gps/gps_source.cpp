#include "drivers/gps/gps_source.hpp"

#include "drivers/gps/gpsd_client.hpp"
#include "drivers/gps/serial_gps_source.hpp"

namespace pointing::drivers::gps {

std::unique_ptr<GpsSource> make_gps_source(boost::asio::io_context& io, const GpsConfig& config,
                                           GpsFixCallback on_fix) {
  if (config.kind == GpsSourceKind::gpsd)
    return std::make_unique<GpsdClient>(io, config.gpsd, std::move(on_fix));
  return std::make_unique<SerialGpsSource>(io, config.serial, std::move(on_fix));
}

}  // namespace pointing::drivers::gps
