#pragma once
// The status socket: a Unix stream socket speaking newline-delimited JSON. Each request line is
// one JSON object {"cmd": "...", ...}; each gets exactly one reply line. Runs entirely on the I/O
// thread's io_context; it only reads published snapshots, so nothing a client does can reach the
// real-time loop. Defences (each counted): requests over max_request_bytes, bad JSON, unknown
// commands (error replies); too many clients, idle clients, clients that flood faster than
// max_requests_per_s or do not read their replies (dropped).
#include <boost/asio/io_context.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "daemon/common/result.hpp"

namespace pointing::status {

struct StatusServerSettings {
  std::string socket_path;
  unsigned socket_mode = 0660;
  int max_clients = 8;
  std::size_t max_request_bytes = 4096;
  double idle_timeout_s = 30.0;
  double max_requests_per_s = 200.0;
  std::size_t max_pending_reply_bytes = 256 * 1024;
};

struct StatusServerCounters {
  std::uint64_t accepted = 0;
  std::uint64_t rejected_too_many = 0;
  std::uint64_t requests = 0;
  std::uint64_t oversized = 0;
  std::uint64_t bad_json = 0;
  std::uint64_t unknown_command = 0;
  std::uint64_t dropped_idle = 0;
  std::uint64_t dropped_flood = 0;
  std::uint64_t dropped_slow_reader = 0;
  int clients = 0;
};

// A command handler gets the whole request object and returns the reply object. Throwing
// std::invalid_argument turns into {"ok":false,"error":what()}.
using CommandHandler = std::function<nlohmann::json(const nlohmann::json& request)>;

class StatusServer {
 public:
  StatusServer(boost::asio::io_context& io, StatusServerSettings settings);
  ~StatusServer();
  StatusServer(const StatusServer&) = delete;
  StatusServer& operator=(const StatusServer&) = delete;

  void add_command(const std::string& name, CommandHandler handler);
  // Binds (replacing a stale socket file), sets the mode, starts accepting.
  Result<void, std::string> start();
  void stop();
  const StatusServerCounters& counters() const { return counters_; }
  const std::string& path() const { return settings_.socket_path; }

 private:
  class Client;
  void accept_next();
  nlohmann::json dispatch(const std::string& line);

  boost::asio::io_context& io_;
  StatusServerSettings settings_;
  boost::asio::local::stream_protocol::acceptor acceptor_;
  std::map<std::string, CommandHandler> commands_;
  StatusServerCounters counters_;
  std::map<Client*, std::shared_ptr<Client>> clients_;
  bool stopped_ = false;
};

}  // namespace pointing::status
