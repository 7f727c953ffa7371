# pointing_bench_world: the simulated payload (scenarios, kinematics, sensor inputs, truth).
add_library(pointing_bench_world STATIC scenario.cpp world.cpp sensor_noise.cpp)
target_link_libraries(pointing_bench_world PUBLIC pointing_options pointing_disturbance pointing_servo_models
                      pointing_sensor_models pointing_sky pointing_samples pointing_fake_gps Eigen3::Eigen)
# Stepped at 1 kHz in real time beside the daemon: optimise even in Debug trees.
target_compile_options(pointing_bench_world PRIVATE $<$<CONFIG:Debug>:-O2>)
