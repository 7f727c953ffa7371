# pointing_gps: NMEA 0183 framing/decoding, the serial receiver source and the gpsd client.
add_library(pointing_gps
  nmea_fields.cpp
  nmea_framer.cpp
  nmea_parser.cpp
  gpsd_tpv.cpp
  serial_gps_source.cpp
  gpsd_client.cpp
  gps_source.cpp)
target_link_libraries(pointing_gps PUBLIC pointing_options pointing_samples pointing_stream_link pointing_common
                                          Boost::boost nlohmann_json::nlohmann_json)
# GCC 12 at -O2/-O3 reports -Wnull-dereference inside Boost.Asio 1.74's scheduler
# (scheduler.ipp:325, after inlining; not our code): silence that one warning for the Asio users.
set_source_files_properties(serial_gps_source.cpp gpsd_client.cpp gps_source.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
