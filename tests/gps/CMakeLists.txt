# GPS driver tests: framing, sentence decoding, real gpsd captures, gpsd itself via gpsfake.
pointing_add_test(NAME gps_nmea_tests
  SOURCES nmea_framer_test.cpp nmea_sentence_test.cpp nmea_capture_test.cpp nmea_random_test.cpp
          nmea_emitter_test.cpp gpsd_tpv_test.cpp
  LIBS pointing_gps pointing_fake_gps nlohmann_json::nlohmann_json)
pointing_add_test(NAME gps_source_tests
  SOURCES serial_source_test.cpp gpsd_client_test.cpp
  LIBS pointing_gps pointing_fake_gps)
