#pragma once
// The daemon's state directory: what the ground calibrations and the operator's sky alignment
// leave for the next start. A file that cannot be stored when it is made (a card mounted
// read-only after an error, a full card, the directory removed) is kept in memory and stored
// again by retry(), so the next start still finds it once the card takes writes again; status
// names what is unsaved. I/O thread only (it allocates and blocks on the card).
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace pointing::app {

class StateStore {
 public:
  explicit StateStore(std::string dir) : dir_(std::move(dir)) {}

  const std::string& dir() const { return dir_; }
  std::string path(const std::string& name) const { return dir_ + "/" + name; }
  std::optional<std::string> read(const std::string& name) const;

  // Stores text as the file `name` now (write, fsync, rename, fsync the directory). Empty on
  // success; else what failed, naming the file, and the text is kept for retry().
  std::string store(const std::string& name, std::string text);
  // Removes the file and any unsaved text for it. Empty on success (or when there was no file);
  // else what failed, and the removal is retried like a store (or the next start would reload it).
  std::string remove(const std::string& name);
  // Stores what is unsaved; a file that fails again stays unsaved.
  void retry();
  bool all_saved() const { return unsaved_.empty(); }

  // {"dir", "unsaved": [names], "store_failures", "last_error"}
  nlohmann::json status() const;

 private:
  std::string apply(const std::string& name, const std::optional<std::string>& text) const;
  // Applies the store (text) or the removal (nullopt) now; on failure keeps it for retry().
  std::string commit(const std::string& name, std::optional<std::string> text);

  std::string dir_;
  std::map<std::string, std::optional<std::string>> unsaved_;  // name → text, or nullopt: remove it
  std::uint64_t store_failures_ = 0;
  std::string last_error_;
};

}  // namespace pointing::app
