#include "daemon/app/state_store.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <spdlog/spdlog.h>

#include "daemon/app/state_file.hpp"

namespace pointing::app {

std::optional<std::string> StateStore::read(const std::string& name) const {
  return read_state_file(path(name));
}

std::string StateStore::apply(const std::string& name, const std::optional<std::string>& text) const {
  if (text) return store_state_file(dir_, path(name), *text);
  if (std::remove(path(name).c_str()) != 0 && errno != ENOENT) {
    return "cannot remove " + path(name) + ": " + std::strerror(errno);
  }
  return {};
}

std::string StateStore::commit(const std::string& name, std::optional<std::string> text) {
  std::string err = apply(name, text);
  if (err.empty()) {
    unsaved_.erase(name);
    return err;
  }
  ++store_failures_;
  last_error_ = err;
  if (unsaved_.find(name) == unsaved_.end()) {
    spdlog::error("state: {}; kept in memory and retried until the card takes it", err);
  }
  unsaved_[name] = std::move(text);
  return err;
}

std::string StateStore::store(const std::string& name, std::string text) {
  return commit(name, std::move(text));
}

std::string StateStore::remove(const std::string& name) { return commit(name, std::nullopt); }

void StateStore::retry() {
  for (auto it = unsaved_.begin(); it != unsaved_.end();) {
    const std::string err = apply(it->first, it->second);
    if (!err.empty()) {
      ++store_failures_;
      last_error_ = err;
      ++it;
      continue;
    }
    spdlog::info("state: {} {} at last", path(it->first), it->second ? "stored" : "removed");
    it = unsaved_.erase(it);
  }
}

nlohmann::json StateStore::status() const {
  nlohmann::json unsaved = nlohmann::json::array();
  for (const auto& entry : unsaved_) unsaved.push_back(entry.first);
  return {{"dir", dir_},
          {"unsaved", unsaved},
          {"store_failures", store_failures_},
          {"last_error", last_error_.empty() ? nlohmann::json() : nlohmann::json(last_error_)}};
}

}  // namespace pointing::app
