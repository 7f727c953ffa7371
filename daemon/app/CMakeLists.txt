# pointing_app: wiring (threads, queues, signals, sd_notify); pointingd and pointingctl.
add_library(pointing_app daemon.cpp devices.cpp device_fault_log.cpp device_wiring.cpp i2c_devices.cpp
            mx28_azimuth.cpp pwm_elevation.cpp gps_receiver.cpp health.cpp health_watchdog.cpp pipeline.cpp rt_loop.cpp
            sd_notify.cpp sky_service.cpp calibration_service.cpp
            accel_calibration_service.cpp alignment_service.cpp state_file.cpp state_store.cpp target_request.cpp
            star_camera.cpp star_solution_feed.cpp)
target_link_libraries(pointing_app PUBLIC pointing_common pointing_samples pointing_config pointing_status
                                          pointing_i2c pointing_servo pointing_gps pointing_starcam pointing_gpio
                                          pointing_sky pointing_estimate pointing_control pointing_telemetry
                                          spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)

add_executable(pointingd pointingd_main.cpp)
target_link_libraries(pointingd PRIVATE pointing_app)

add_executable(pointingctl pointingctl_main.cpp target_args.cpp)
target_link_libraries(pointingctl PRIVATE pointing_options pointing_config pointing_sky pointing_telemetry
                                          nlohmann_json::nlohmann_json)
# GCC 12 at -O2/-O3 reports -Wnull-dereference inside Boost.Asio 1.74's scheduler (see
# drivers/servo/CMakeLists.txt): silence that one warning where the app inlines Asio's run loop.
set_source_files_properties(devices.cpp mx28_azimuth.cpp star_camera.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
