#pragma once
// One reader per group of config tables. Each reads its tables from the root section into the
// typed structs and reports every problem through the section's ConfigErrors.
#include "daemon/config/config_reader.hpp"
#include "daemon/config/daemon_config.hpp"

namespace pointing::config {

void read_daemon_section(Section s, DaemonSettings& d);
// [i2c] [imu] [ak8975] [magnetometer] [azimuth_servo] [elevation_servo] [gps] [gpio]
void read_device_sections(Section& root, DevicesConfig& d);
// A GPIO line as an inline table { chip = "gpiochip0", line = 17, active_low = false }.
std::optional<drivers::gpio::LineConfig> read_line(Section& parent, std::string_view key);

}  // namespace pointing::config
