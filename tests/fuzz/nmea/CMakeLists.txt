# libFuzzer target for the NMEA parser (configure with the "fuzz" preset).
pointing_add_fuzzer(NAME nmea_fuzz SOURCES nmea_fuzz.cpp LIBS pointing_gps)
