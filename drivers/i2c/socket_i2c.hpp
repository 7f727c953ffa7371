#pragma once
// I2C over a Unix stream socket to I2cSocketServer (tests/fakes/i2c), so the bench's fake chips
// can live in another process while the daemon runs its real drivers. Protocol: README.md.
// Every transaction has a deadline (poll() on the socket); on a timeout or a broken frame the
// connection is dropped and re-opened by the next transaction, so a late reply can never be
// taken for the answer to a later request. The caller is never blocked beyond the deadline.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "daemon/common/result.hpp"
#include "drivers/i2c/i2c_bus.hpp"
#include "drivers/i2c/open_error.hpp"

namespace pointing::drivers::i2c {

struct SocketI2cOptions {
  // Per transaction. A real 15-byte read at 400 kHz takes ~0.4 ms; the margin is for a loaded bench
  // host (the fake chips share the CPU with the daemon). Bounds how long poll() can block.
  std::int64_t timeout_ns = 50'000'000;
};

class SocketI2c final : public I2cBus {
 public:
  // Connects once to check the server is there (start-up error names the path).
  static Result<std::unique_ptr<SocketI2c>, OpenError> connect(const std::string& path,
                                                               SocketI2cOptions options = {});
  ~SocketI2c() override;
  SocketI2c(const SocketI2c&) = delete;
  SocketI2c& operator=(const SocketI2c&) = delete;

  I2cStatus write_read(std::uint8_t addr7, std::span<const std::uint8_t> tx,
                       std::span<std::uint8_t> rx) override;
  std::string name() const override { return "socket:" + path_; }
  std::uint64_t reconnects() const { return reconnects_; }

 private:
  SocketI2c(std::string path, SocketI2cOptions options) : path_(std::move(path)), options_(options) {}
  int open_socket();  // returns errno or 0
  void drop();

  std::string path_;
  SocketI2cOptions options_;
  int fd_ = -1;
  std::uint16_t seq_ = 0;
  std::uint64_t reconnects_ = 0;
  std::vector<std::uint8_t> out_;
  std::vector<std::uint8_t> in_;
};

}  // namespace pointing::drivers::i2c
