# Servo driver tests: codecs (pure), bus and MX-28 over real PTYs against FakeMx28, PWM servo over
# a fake sysfs tree; and the servo benchmark.
pointing_add_test(NAME servo_codec_test SOURCES test_dynamixel_codec.cpp test_mx28_units.cpp LIBS pointing_servo)
pointing_add_test(NAME servo_bus_test SOURCES test_dynamixel_bus.cpp LIBS pointing_servo pointing_fake_servo)
pointing_add_test(NAME servo_mx28_test SOURCES test_mx28.cpp LIBS pointing_servo pointing_fake_servo)
pointing_add_test(NAME servo_pwm_test SOURCES test_pwm_servo.cpp LIBS pointing_servo pointing_fake_servo)
pointing_add_benchmark(NAME servo_bench SOURCES servo_bench.cpp LIBS pointing_servo pointing_fake_servo)
