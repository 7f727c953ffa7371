# pointing_fake_i2c: register-level fakes of the MPU-9150 (+ AK8975), HMC5883L, an in-process
# fake bus and the socket server that lets them serve a daemon in another process. Used by the
# driver tests and by the bench (tests/bench), which feeds the physical inputs from its world.
add_library(pointing_fake_i2c STATIC
  fake_i2c_bus.cpp
  fake_ak8975.cpp
  fake_mpu9150.cpp
  fake_hmc5883l.cpp
  i2c_socket_server.cpp)
target_link_libraries(pointing_fake_i2c PUBLIC pointing_options pointing_i2c pointing_samples Threads::Threads)
