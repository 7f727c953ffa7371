# pointing_fake_gps: an NMEA receiver played on a PTY, for the GPS tests and the bench.
add_library(pointing_fake_gps nmea_emitter.cpp)
target_link_libraries(pointing_fake_gps PUBLIC pointing_options pointing_fake_serial)
