# libFuzzer target for the NMEA parser (configure with the "fuzz" preset). The parser's sources
# are compiled into the target itself so that they carry the fuzzer's coverage instrumentation
# (pointing_add_fuzzer instruments the target's own sources only, not linked libraries).
set(_gps ${CMAKE_SOURCE_DIR}/drivers/gps)
pointing_add_fuzzer(NAME nmea_fuzz
  SOURCES nmea_fuzz.cpp ${_gps}/nmea_fields.cpp ${_gps}/nmea_framer.cpp ${_gps}/nmea_parser.cpp
  LIBS pointing_samples)
