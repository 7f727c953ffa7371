#pragma once
// Server side of the I2C socket transport (protocol: drivers/i2c/README.md). Listens on a Unix
// stream socket and runs each request frame as one transaction on a backend bus (normally a
// FakeI2cBus with fake chips on it, which routes by address). Serves any number of clients, one
// after another or at once; a client that sends a malformed frame is disconnected (a byte stream
// cannot be resynchronised safely) and the server carries on. Runs its own thread (start/stop)
// or is driven by poll_once() from the caller's loop.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/i2c/i2c_bus.hpp"

namespace pointing::fakes::i2c {

struct I2cSocketServerStats {
  std::uint64_t clients_accepted = 0;
  std::uint64_t frames_ok = 0;
  std::uint64_t frames_bad = 0;   // malformed frames (client dropped)
  std::uint64_t disconnects = 0;  // clients gone (EOF, error, or dropped)
};

class I2cSocketServer {
 public:
  // Binds and listens (removing a stale socket file); throws std::runtime_error on failure.
  I2cSocketServer(std::string path, drivers::i2c::I2cBus& backend);
  ~I2cSocketServer();
  I2cSocketServer(const I2cSocketServer&) = delete;
  I2cSocketServer& operator=(const I2cSocketServer&) = delete;

  void start();  // serve from a background thread
  void stop();   // joins the thread; safe to call twice
  // One poll() round of at most timeout_ms: accepts, reads, answers. Not with start().
  void poll_once(int timeout_ms);

  // Delay before each response (simulates a stalled bus so client deadlines can be tested).
  void set_response_delay_ns(std::int64_t delay_ns) { delay_ns_ = delay_ns; }
  I2cSocketServerStats stats() const;
  const std::string& path() const { return path_; }

 private:
  struct Client {
    int fd = -1;
    std::vector<std::uint8_t> in;
  };
  bool serve_client(Client& c);  // false: drop it

  std::string path_;
  drivers::i2c::I2cBus& backend_;
  int listen_fd_ = -1;
  std::vector<Client> clients_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::int64_t> delay_ns_{0};
  mutable std::mutex stats_m_;
  I2cSocketServerStats stats_;
};

}  // namespace pointing::fakes::i2c
