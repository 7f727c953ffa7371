# Sky module tests (daemon/sky/README.md lists which test verifies which SKY-n requirement).
pointing_add_test(NAME sky_tests
  SOURCES sky_cases_test.cpp
  LIBS pointing_sky)
target_compile_definitions(sky_tests PRIVATE POINTING_SKY_SOURCE_DIR_FALLBACK="${CMAKE_SOURCE_DIR}")
pointing_add_benchmark(NAME sky_bench SOURCES sky_bench.cpp LIBS pointing_sky)
