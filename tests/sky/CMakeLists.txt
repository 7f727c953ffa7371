# Sky module tests (daemon/sky/README.md lists which test verifies which SKY-n requirement).
pointing_add_test(NAME sky_tests
  SOURCES sky_cases_test.cpp observed_test.cpp tracker_test.cpp time_test.cpp target_test.cpp atmosphere_test.cpp
  wmm_test.cpp plan_test.cpp
  LIBS pointing_sky)
if(TARGET sky_tests)
  # Used when the binary runs outside CTest (which sets POINTING_SOURCE_DIR).
  target_compile_definitions(sky_tests PRIVATE POINTING_SKY_SOURCE_DIR_FALLBACK="${CMAKE_SOURCE_DIR}")
endif()
pointing_add_benchmark(NAME sky_bench SOURCES sky_bench.cpp LIBS pointing_sky)
