# GPS driver tests: framing, sentence decoding, real gpsd captures, gpsd itself via gpsfake.
pointing_add_test(NAME gps_nmea_tests
  SOURCES nmea_framer_test.cpp nmea_sentence_test.cpp nmea_capture_test.cpp nmea_random_test.cpp
          nmea_emitter_test.cpp gpsd_tpv_test.cpp
  LIBS pointing_gps pointing_fake_gps nlohmann_json::nlohmann_json)
pointing_add_test(NAME gps_source_tests
  SOURCES serial_source_test.cpp gpsd_client_test.cpp
  LIBS pointing_gps pointing_fake_gps)
pointing_add_benchmark(NAME gps_bench SOURCES gps_bench.cpp LIBS pointing_gps)
# Boost.Asio 1.74 trips GCC 12's -Wnull-dereference at -O2 (see drivers/gps/CMakeLists.txt).
set_source_files_properties(serial_source_test.cpp gpsd_client_test.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
