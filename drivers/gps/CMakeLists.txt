# pointing_gps: NMEA 0183 framing/decoding, the serial receiver source and the gpsd client.
add_library(pointing_gps
  nmea_fields.cpp
  nmea_framer.cpp
  nmea_parser.cpp
  gpsd_tpv.cpp
  serial_gps_source.cpp
  gpsd_client.cpp
  gps_source.cpp)
target_link_libraries(pointing_gps PUBLIC pointing_options pointing_samples pointing_common
                                          Boost::boost nlohmann_json::nlohmann_json)
