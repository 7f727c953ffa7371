pointing_add_test(NAME daemon_tests SOURCES daemon_test.cpp cli_tools_test.cpp health_test.cpp command_permission_test.cpp status_abuse_test.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 120)
# The test drives the real binaries.
if(TARGET daemon_tests)
  add_dependencies(daemon_tests pointingd pointingctl)
endif()
pointing_add_test(NAME rt_loop_tests SOURCES rt_loop_test.cpp LIBS pointing_app)
pointing_add_test(NAME health_tests SOURCES health_monitor_test.cpp LIBS pointing_app)
pointing_add_benchmark(NAME app_bench SOURCES app_bench.cpp LIBS pointing_app)
if(TARGET pointing_sensor_models)
  pointing_add_test(NAME accel_calibration_service_tests SOURCES accel_calibration_service_test.cpp
                    LIBS pointing_app pointing_sensor_models)
endif()
pointing_add_test(NAME pipeline_tests SOURCES pipeline_sky_test.cpp pipeline_star_camera_test.cpp LIBS pointing_app)
pointing_add_test(NAME alignment_service_tests SOURCES alignment_service_test.cpp state_store_test.cpp LIBS pointing_app)
pointing_add_test(NAME target_request_tests SOURCES target_request_test.cpp ${PROJECT_SOURCE_DIR}/daemon/app/target_args.cpp
                  LIBS pointing_app)
pointing_add_test(NAME sky_service_tests SOURCES sky_service_test.cpp LIBS pointing_app)
# The RT loop's period while the status socket is abused (daemon/status/README.md): a benchmark, run by hand.
if(POINTING_BUILD_TESTS)
  add_executable(status_abuse_bench status_abuse_bench.cpp)
  target_link_libraries(status_abuse_bench PRIVATE pointing_options nlohmann_json::nlohmann_json)
  add_dependencies(status_abuse_bench pointingd)
endif()
# Devices from a config against real drivers and in-process fakes (PTY servo, socket I2C, fake PWM).
pointing_add_test(NAME app_devices_tests SOURCES devices_startup_test.cpp devices_wiring_test.cpp
                  LIBS pointing_app pointing_fake_servo pointing_fake_i2c TIMEOUT 180)
set_source_files_properties(devices_startup_test.cpp devices_wiring_test.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
