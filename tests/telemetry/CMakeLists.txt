# Telemetry tests: format/schema units, reader recovery, the logger thread, kill -9 crash safety,
# the export tool, the plot script; plus the stress writer and the benchmark.
add_executable(telemetry-stress-writer stress_writer.cpp)
target_link_libraries(telemetry-stress-writer PRIVATE pointing_options pointing_telemetry)

pointing_add_test(NAME telemetry_format_tests SOURCES schema_format_test.cpp reader_recovery_test.cpp export_test.cpp
                  LIBS pointing_telemetry)
pointing_add_test(NAME telemetry_logger_tests SOURCES logger_test.cpp LIBS pointing_telemetry spdlog::spdlog)
pointing_add_test(NAME telemetry_crash_tests SOURCES crash_test.cpp LIBS pointing_telemetry TIMEOUT 90)
if(TARGET telemetry_crash_tests)
  add_dependencies(telemetry_crash_tests telemetry-stress-writer)
endif()

pointing_add_benchmark(NAME telemetry_bench SOURCES telemetry_bench.cpp LIBS pointing_telemetry spdlog::spdlog)

# plot_log.py on a log the stress writer produced. Debian's python3 (python3-matplotlib); exits 77
# (skipped) when matplotlib is missing.
find_program(POINTING_SYSTEM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT POINTING_SYSTEM_PYTHON3)
  find_program(POINTING_SYSTEM_PYTHON3 NAMES python3)
endif()
if(POINTING_SYSTEM_PYTHON3)
  set(_plot_dir ${CMAKE_CURRENT_BINARY_DIR}/plot_test)
  add_test(NAME telemetry_plot_log
           COMMAND sh -c "rm -rf '${_plot_dir}' && '$<TARGET_FILE:telemetry-stress-writer>' --dir '${_plot_dir}/logs' --duration-s 2 --rotate-bytes 65536 >/dev/null && '${POINTING_SYSTEM_PYTHON3}' '${CMAKE_SOURCE_DIR}/scripts/plot_log.py' '${_plot_dir}'/logs/*.ptlm --out '${_plot_dir}/plots' --check")
  set_tests_properties(telemetry_plot_log PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()

pointing_add_fuzzer(NAME telemetry_reader_fuzz SOURCES reader_fuzz.cpp LIBS pointing_telemetry)
