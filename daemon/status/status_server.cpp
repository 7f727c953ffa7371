#include "daemon/status/status_server.hpp"

#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <boost/asio/read.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <deque>

namespace pointing::status {

namespace asio = boost::asio;
using stream = asio::local::stream_protocol;

class StatusServer::Client : public std::enable_shared_from_this<Client> {
 public:
  Client(StatusServer& server, stream::socket socket)
      : server_(server), socket_(std::move(socket)), idle_timer_(server.io_) {}

  void start() {
    arm_idle_timer();
    read_more();
  }

  void send_and_close(const nlohmann::json& reply) {
    closing_ = true;
    queue_reply(reply);
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    boost::system::error_code ignored;
    idle_timer_.cancel();
    socket_.shutdown(stream::socket::shutdown_both, ignored);
    socket_.close(ignored);
    StatusServer& server = server_;
    server.clients_.erase(this);  // may destroy *this once handlers holding self return
    server.counters_.clients = static_cast<int>(server.clients_.size());
  }

 private:
  void arm_idle_timer() {
    idle_timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(server_.settings_.idle_timeout_s)));
    idle_timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
      if (ec || self->closed_) return;
      ++self->server_.counters_.dropped_idle;
      self->close();
    });
  }

  void read_more() {
    socket_.async_read_some(asio::buffer(chunk_),
                            [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
                              if (self->closed_) return;
                              if (ec) {
                                self->close();
                                return;
                              }
                              self->on_bytes(n);
                            });
  }

  void on_bytes(std::size_t n) {
    arm_idle_timer();
    pending_.append(chunk_.data(), n);
    std::size_t pos;
    while (!closing_ && (pos = pending_.find('\n')) != std::string::npos) {
      std::string line = pending_.substr(0, pos);
      pending_.erase(0, pos + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.size() > server_.settings_.max_request_bytes) {
        ++server_.counters_.oversized;
        send_and_close({{"ok", false}, {"error", fmt::format("request exceeds {} bytes", server_.settings_.max_request_bytes)}});
        return;
      }
      if (line.empty()) continue;
      if (!admit_request()) {
        ++server_.counters_.dropped_flood;
        send_and_close({{"ok", false}, {"error", "too many requests: client dropped"}});
        return;
      }
      queue_reply(server_.dispatch(line));
    }
    if (pending_.size() > server_.settings_.max_request_bytes) {
      ++server_.counters_.oversized;
      send_and_close({{"ok", false}, {"error", fmt::format("request exceeds {} bytes", server_.settings_.max_request_bytes)}});
      return;
    }
    if (!closing_) read_more();
  }

  // Token bucket: a burst of one second's allowance, refilled at max_requests_per_s.
  bool admit_request() {
    const auto now = std::chrono::steady_clock::now();
    const double rate = server_.settings_.max_requests_per_s;
    if (!bucket_started_) {
      tokens_ = rate;
      bucket_started_ = true;
    } else {
      tokens_ = std::min(rate, tokens_ + std::chrono::duration<double>(now - last_refill_).count() * rate);
    }
    last_refill_ = now;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

  void queue_reply(const nlohmann::json& reply) {
    std::string text = reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    text += '\n';
    outbox_bytes_ += text.size();
    outbox_.push_back(std::move(text));
    if (outbox_bytes_ > server_.settings_.max_pending_reply_bytes) {
      // The client sends requests but does not read replies: drop it rather than buffer forever.
      ++server_.counters_.dropped_slow_reader;
      close();
      return;
    }
    if (!writing_) write_next();
  }

  void write_next() {
    if (outbox_.empty()) {
      writing_ = false;
      if (closing_) close();
      return;
    }
    writing_ = true;
    asio::async_write(socket_, asio::buffer(outbox_.front()),
                      [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                        if (self->closed_) return;
                        if (ec) {
                          self->close();
                          return;
                        }
                        self->outbox_bytes_ -= self->outbox_.front().size();
                        self->outbox_.pop_front();
                        self->write_next();
                      });
  }

  StatusServer& server_;
  stream::socket socket_;
  asio::steady_timer idle_timer_;
  std::array<char, 1024> chunk_{};
  std::string pending_;
  std::deque<std::string> outbox_;
  std::size_t outbox_bytes_ = 0;
  bool writing_ = false;
  bool closing_ = false;
  bool closed_ = false;
  bool bucket_started_ = false;
  double tokens_ = 0;
  std::chrono::steady_clock::time_point last_refill_{};
};

StatusServer::StatusServer(asio::io_context& io, StatusServerSettings settings)
    : io_(io), settings_(std::move(settings)), acceptor_(io) {}

StatusServer::~StatusServer() { stop(); }

void StatusServer::add_command(const std::string& name, CommandHandler handler) {
  commands_[name] = std::move(handler);
}

Result<void, std::string> StatusServer::start() {
  const std::string& path = settings_.socket_path;
  // A socket file left by a crashed instance is replaced; a live one is not stolen.
  {
    boost::system::error_code ec;
    stream::socket probe(io_);
    probe.connect(stream::endpoint(path), ec);
    if (!ec) return Unexpected{fmt::format("status socket {} is in use by another running daemon", path)};
  }
  ::unlink(path.c_str());
  boost::system::error_code ec;
  acceptor_.open(stream(), ec);
  if (!ec) acceptor_.bind(stream::endpoint(path), ec);
  if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) return Unexpected{fmt::format("cannot listen on status socket {}: {}", path, ec.message())};
  if (::chmod(path.c_str(), settings_.socket_mode) != 0) {
    return Unexpected{fmt::format("cannot set mode {:o} on status socket {}", settings_.socket_mode, path)};
  }
  accept_next();
  return {};
}

void StatusServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  boost::system::error_code ignored;
  if (acceptor_.is_open()) {
    acceptor_.close(ignored);
    ::unlink(settings_.socket_path.c_str());
  }
  auto clients = clients_;
  for (auto& [raw, client] : clients) client->close();
}

void StatusServer::accept_next() {
  acceptor_.async_accept([this](const boost::system::error_code& ec, stream::socket socket) {
    if (stopped_) return;
    if (!ec) {
      auto client = std::make_shared<Client>(*this, std::move(socket));
      clients_[client.get()] = client;
      if (static_cast<int>(clients_.size()) > settings_.max_clients) {
        ++counters_.rejected_too_many;
        client->send_and_close({{"ok", false}, {"error", fmt::format("too many clients (max {})", settings_.max_clients)}});
      } else {
        ++counters_.accepted;
        client->start();
      }
    }
    counters_.clients = static_cast<int>(clients_.size());
    accept_next();
  });
}

nlohmann::json StatusServer::dispatch(const std::string& line) {
  ++counters_.requests;
  nlohmann::json request = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (request.is_discarded() || !request.is_object()) {
    ++counters_.bad_json;
    return {{"ok", false}, {"error", "request is not a JSON object (expected {\"cmd\": ...})"}};
  }
  auto cmd = request.find("cmd");
  if (cmd == request.end() || !cmd->is_string()) {
    ++counters_.bad_json;
    return {{"ok", false}, {"error", "request has no string \"cmd\""}};
  }
  auto handler = commands_.find(cmd->get<std::string>());
  if (handler == commands_.end()) {
    ++counters_.unknown_command;
    std::string known;
    for (const auto& [name, h] : commands_) known += (known.empty() ? "" : ", ") + name;
    return {{"ok", false}, {"error", fmt::format("unknown command \"{}\" (known: {})", cmd->get<std::string>(), known)}};
  }
  try {
    return handler->second(request);
  } catch (const std::exception& e) {
    return {{"ok", false}, {"error", e.what()}};
  }
}

}  // namespace pointing::status
