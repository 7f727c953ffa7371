# pointing_servo_models: discrete-time servo plants for tests, pointing-eval and the bench
# (the paper's transfer function, an MX-28 consistent with its datasheet, the elevation PWM servo).
add_library(pointing_servo_models STATIC paper_tf.cpp mx28_model.cpp pwm_servo_model.cpp)
target_link_libraries(pointing_servo_models PUBLIC pointing_options Eigen3::Eigen)

pointing_add_test(NAME servo_models_tests SOURCES servo_models_test.cpp LIBS pointing_servo_models)
