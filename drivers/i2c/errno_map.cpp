#include "drivers/i2c/errno_map.hpp"

#include <cerrno>

namespace pointing::drivers::i2c {

const char* to_string(I2cError e) noexcept {
  switch (e) {
    case I2cError::none:
      return "ok";
    case I2cError::nack:
      return "NACK";
    case I2cError::timeout:
      return "timeout";
    case I2cError::bus_error:
      return "bus error";
    case I2cError::arbitration_lost:
      return "arbitration lost";
    case I2cError::no_device:
      return "no such adapter";
    case I2cError::io_error:
      return "I/O error";
    case I2cError::bad_length:
      return "bad length";
    case I2cError::not_supported:
      return "not supported by adapter";
    case I2cError::protocol:
      return "protocol error";
    case I2cError::disconnected:
      return "disconnected";
  }
  return "unknown";
}

I2cError classify_errno(int sys_errno) noexcept {
  switch (sys_errno) {
    case 0:
      return I2cError::none;
    case ENXIO:      // fault-codes.rst: no ACK in the address phase
    case EREMOTEIO:  // i2c-bcm2835: ERR status bit (NACK on address or data)
      return I2cError::nack;
    case ETIMEDOUT:
      return I2cError::timeout;
    case EAGAIN:
      return I2cError::arbitration_lost;
    case EBUSY:
    case ESHUTDOWN:
      return I2cError::bus_error;
    case EOPNOTSUPP:
      return I2cError::not_supported;
    case EPROTO:
    case EBADMSG:
      return I2cError::protocol;
    case EINVAL:
    case EMSGSIZE:
      return I2cError::bad_length;
    case ENOENT:
    case ENODEV:
      return I2cError::no_device;
    case EIO:
    default:
      return I2cError::io_error;
  }
}

bool is_transient(I2cError e) noexcept {
  switch (e) {
    case I2cError::nack:
    case I2cError::timeout:
    case I2cError::bus_error:
    case I2cError::arbitration_lost:
    case I2cError::io_error:
      return true;
    default:
      return false;
  }
}

}  // namespace pointing::drivers::i2c
