# pointing_estimate: attitude from IMU + magnetometer (see README.md). Pure: samples in, attitude out.
add_library(pointing_estimate STATIC
  tkj_kalman.cpp paper_estimator.cpp mekf.cpp thermal_model.cpp gravity_reference.cpp pendulum_notch.cpp heading_reference.cpp
  field_direction_reference.cpp gps_velocity_reference.cpp gps_latency_estimator.cpp zero_rate_reference.cpp rest_detector.cpp gyro_bias.cpp mag_calibration.cpp accel_calibration.cpp
  estimator_factory.cpp star_camera_reference.cpp)
target_link_libraries(pointing_estimate PUBLIC pointing_options pointing_samples Eigen3::Eigen
                                        PRIVATE nlohmann_json::nlohmann_json)
