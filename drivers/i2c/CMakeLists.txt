# pointing_i2c: the I2C bus interface, its Linux i2c-dev and socket transports, and the chip
# drivers (MPU-9150, AK8975, HMC5883L). See README.md.
add_library(pointing_i2c STATIC
  errno_map.cpp
  linux_i2c_dev.cpp
  socket_protocol.cpp
  socket_i2c.cpp
  driver_health.cpp
  mpu9150/mpu9150.cpp
  ak8975/ak8975.cpp
  hmc5883l/hmc5883l.cpp)
target_link_libraries(pointing_i2c PUBLIC pointing_options pointing_common pointing_samples)
