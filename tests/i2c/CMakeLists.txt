# Tests for drivers/i2c against the fakes in tests/fakes/i2c; requirement ids in drivers/i2c/README.md.
pointing_add_test(NAME i2c_tests TIMEOUT 60
  SOURCES bus_test.cpp socket_test.cpp mpu9150_test.cpp ak8975_test.cpp hmc5883l_test.cpp
  LIBS pointing_i2c pointing_fake_i2c)
pointing_add_benchmark(NAME i2c_bench SOURCES i2c_bench.cpp LIBS pointing_i2c pointing_fake_i2c)
