# daemon/estimate tests, the known-truth scenarios they share with `pointing-eval fusion`, and the
# estimator benchmark.
if(NOT TARGET pointing_disturbance OR NOT TARGET pointing_sensor_models)
  message(STATUS "tests/estimate: waiting for tests/models/{disturbance,sensors}")
  return()
endif()

# Scenarios + run_fusion_eval (tests/eval/fusion_eval.cpp); pointing-eval links this one library.
add_library(pointing_fusion_eval STATIC fusion_scenarios.cpp ${CMAKE_SOURCE_DIR}/tests/eval/fusion_eval.cpp)
target_link_libraries(pointing_fusion_eval PUBLIC pointing_options pointing_estimate pointing_sensor_models
                                                  pointing_disturbance nlohmann_json::nlohmann_json)

pointing_add_test(NAME estimate_tests
  SOURCES tkj_kalman_test.cpp mekf_test.cpp mekf_gps_velocity_test.cpp fusion_test.cpp gyro_bias_test.cpp mag_calibration_test.cpp mag_planar_fit_test.cpp
          sensor_models_test.cpp accel_calibration_test.cpp mekf_field_direction_test.cpp
          mekf_field_gate_test.cpp rest_detector_test.cpp mekf_state_test.cpp gravity_reference_test.cpp
          pendulum_notch_test.cpp heading_reference_test.cpp field_direction_reference_test.cpp
          gps_velocity_reference_test.cpp gps_latency_estimator_test.cpp zero_rate_reference_test.cpp thermal_model_test.cpp
          star_camera_reference_test.cpp
  LIBS pointing_fusion_eval)
pointing_add_benchmark(NAME estimate_bench SOURCES estimate_bench.cpp LIBS pointing_fusion_eval)
