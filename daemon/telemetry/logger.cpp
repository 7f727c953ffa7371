#include "daemon/telemetry/logger.hpp"

#include <pthread.h>
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "daemon/common/mono_clock.hpp"
#include "daemon/telemetry/format.hpp"
#include "daemon/telemetry/log_directory.hpp"
#include "daemon/telemetry/schema.hpp"

namespace pointing::telemetry {
namespace {

std::string read_boot_id() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id;
}

std::int64_t thread_cpu_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec;
}

std::int64_t to_ns(std::chrono::nanoseconds d) { return d.count(); }

spdlog::level::level_enum spd_level(std::uint8_t severity) {
  switch (static_cast<Severity>(severity)) {
    case Severity::debug:
      return spdlog::level::debug;
    case Severity::info:
      return spdlog::level::info;
    case Severity::warning:
      return spdlog::level::warn;
    case Severity::error:
      return spdlog::level::err;
  }
  return spdlog::level::info;
}

}  // namespace

TelemetryLogger::TelemetryLogger(TelemetryLoggerConfig config, std::shared_ptr<LogFileIo> io)
    : config_(std::move(config)),
      io_(io ? std::move(io) : std::make_shared<PosixLogFileIo>()),
      queue_(std::make_unique<SpscQueue<TelemetryRecord, kMaxQueueCapacity>>()) {}

TelemetryLogger::~TelemetryLogger() { stop(); }

Result<void, std::string> TelemetryLogger::start() {
  if (thread_.joinable()) return Unexpected<std::string>{"telemetry logger already started"};
  if (config_.dir.empty()) return Unexpected<std::string>{"telemetry.dir is empty"};
  if (config_.fsync_period <= std::chrono::milliseconds{0} || config_.fsync_period > std::chrono::seconds{1})
    return Unexpected<std::string>{"telemetry.fsync_period must be in (0, 1000] ms"};
  if (config_.write_chunk_bytes < 4096 || config_.write_chunk_bytes > 65536)
    return Unexpected<std::string>{"telemetry.write_chunk_bytes must be in [4096, 65536]"};
  if (config_.queue_capacity < 16 || config_.queue_capacity > kMaxQueueCapacity)
    return Unexpected<std::string>{
        fmt::format("telemetry.queue_capacity must be in [16, {}]", kMaxQueueCapacity)};
  if (config_.rotate_bytes < 4096) return Unexpected<std::string>{"telemetry.rotate_bytes must be >= 4096"};
  if (config_.poll_period <= std::chrono::milliseconds{0} || config_.poll_period > config_.fsync_period)
    return Unexpected<std::string>{"telemetry.poll_period must be in (0, fsync_period]"};

  // A write past RLIMIT_FSIZE raises SIGXFSZ, whose default action ends the process.
  struct sigaction old {};
  if (::sigaction(SIGXFSZ, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) ::signal(SIGXFSZ, SIG_IGN);

  int err = 0;
  const auto existing = list_log_files(config_.dir, config_.file_prefix, err);
  run_ = existing.empty() ? 0 : existing.back().run + 1;
  part_ = 0;
  buffer_.reserve(config_.write_chunk_bytes + 2 * (kMaxPayload + kFrameOverhead));
  stop_requested_.store(false);
  const std::int64_t now = mono_now_ns();
  last_sync_ns_ = now;
  open_next_file(now);
  publish_stats();
  thread_ = std::thread([this] { run(); });
  ::pthread_setname_np(thread_.native_handle(), "telemetry");
  return {};
}

void TelemetryLogger::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(wake_mutex_);
    stop_requested_.store(true);
  }
  wake_.notify_all();
  thread_.join();
}

bool TelemetryLogger::log(const TelemetryRecord& record) noexcept {
  // Soft capacity below the ring's compile-time size: pushed() is this thread's own counter and
  // popped_ is published by the consumer, so the difference is an upper bound of the queue depth.
  const std::uint64_t depth = queue_->pushed() - popped_.load(std::memory_order_acquire);
  if (depth >= config_.queue_capacity) {
    soft_dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return queue_->push(record);
}

void TelemetryLogger::run() {
  while (true) {
    {
      std::unique_lock lock(wake_mutex_);
      wake_.wait_for(lock, config_.poll_period, [this] { return stop_requested_.load(); });
    }
    const bool final_pass = stop_requested_.load();
    service(final_pass);
    if (final_pass) break;
  }
}

void TelemetryLogger::service(bool final_pass) {
  std::int64_t now = mono_now_ns();
  if (reopen_requested_.exchange(false, std::memory_order_relaxed)) {
    close_file(true);
    next_retry_ns_ = 0;
    ++part_;
    open_next_file(now);
  }
  if (fd_ < 0 && now >= next_retry_ns_) open_next_file(now);

  queue_->consume_all([&](const TelemetryRecord& r) {
    handle_record(r, now);
    popped_.fetch_add(1, std::memory_order_release);
  });
  now = mono_now_ns();
  if (final_pass) last_dropout_ns_ = 0;
  report_dropouts(now);

  if (fd_ >= 0) {
    const bool rotate_time =
        config_.rotate_period.count() > 0 && now - file_open_ns_ >= to_ns(config_.rotate_period);
    if (final_pass) {
      sync_now(now);
      close_file(false);
    } else if (rotate_time) {
      rotate(now);
    } else if (now - last_sync_ns_ >= to_ns(config_.fsync_period)) {
      sync_now(now);
    }
  }
  if (now - last_limits_check_ns_ >= to_ns(config_.fsync_period)) enforce_disk_limits(now);
  local_.logger_cpu_ns = thread_cpu_ns();
  ++local_.service_passes;
  publish_stats();
}

void TelemetryLogger::handle_record(const TelemetryRecord& r, std::int64_t now_ns) {
  std::visit(
      [&](const auto& rec) {
        // Remember the latest UTC<->mono relation so the logger's own events carry UTC too.
        if (rec.utc_source != static_cast<std::uint8_t>(UtcSource::none)) {
          utc_minus_mono_ns_ = rec.utc_ns - rec.t_mono_ns;
          utc_source_ = static_cast<UtcSource>(rec.utc_source);
        }
        if constexpr (std::is_same_v<std::decay_t<decltype(rec)>, EventRecord>) {
          // The journal gets the human-readable copy, from this thread, never the RT thread.
          const auto code = static_cast<EventCode>(rec.code);
          if (!journaled_at_source(code)) {
            spdlog::log(spd_level(rec.severity), "event {} value={}: {}", to_string(code), rec.value,
                        std::string(rec.text.data(), strnlen(rec.text.data(), rec.text.size())));
          }
        }
      },
      r);
  if (fd_ < 0) {
    ++local_.records_discarded;
    return;
  }
  append(r);
  if (file_bytes_ + buffer_.size() >= config_.rotate_bytes) {
    rotate(now_ns);  // checked per record, so a part overshoots rotate_bytes by at most one frame
  } else if (buffer_.size() >= config_.write_chunk_bytes) {
    if (const int err = flush_buffer(); err != 0) enter_degraded(now_ns, err, "write");
  }
}

void TelemetryLogger::rotate(std::int64_t now_ns) {
  close_file(true);
  ++part_;
  open_next_file(now_ns);
  append_event(now_ns, EventCode::log_rotated, Severity::info, part_,
               fmt::format("run {} part {}", run_, part_));
}

void TelemetryLogger::append(const TelemetryRecord& r) {
  std::visit(
      [&](const auto& rec) {
        using R = std::decay_t<decltype(rec)>;
        encode_frame(static_cast<std::uint8_t>(KindOf<R>::value), next_seq_++,
                     std::span<const std::byte>(reinterpret_cast<const std::byte*>(&rec), sizeof rec),
                     buffer_);
      },
      r);
  ++buffered_records_;
}

void TelemetryLogger::append_event(std::int64_t now_ns, EventCode code, Severity sev, std::int64_t value,
                                   const std::string& text) {
  spdlog::log(spd_level(static_cast<std::uint8_t>(sev)), "telemetry: {}", text);
  if (fd_ < 0) return;
  const UtcStamp utc =
      utc_source_ == UtcSource::none ? UtcStamp{} : UtcStamp{now_ns + utc_minus_mono_ns_, utc_source_};
  append(make_event_record(now_ns, utc, code, sev, value, text));
}

void TelemetryLogger::report_dropouts(std::int64_t now_ns) {
  // Like ULog's dropout message: once there is room again, say how many records never arrived.
  // At most one per fsync period, so an overloaded logger does not flood the card and the journal.
  const std::uint64_t dropped = queue_->dropped() + soft_dropped_.load(std::memory_order_relaxed);
  if (dropped == drops_reported_ || fd_ < 0 || now_ns - last_dropout_ns_ < to_ns(config_.fsync_period))
    return;
  last_dropout_ns_ = now_ns;
  const std::uint64_t n = dropped - drops_reported_;
  drops_reported_ = dropped;
  append_event(now_ns, EventCode::log_dropout, Severity::warning, static_cast<std::int64_t>(n),
               fmt::format("dropped {} records", n));
}

int TelemetryLogger::flush_buffer() {
  if (buffer_.empty()) return 0;
  const int err = io_->write_all(fd_, buffer_.data(), buffer_.size());
  if (err != 0) return err;
  local_.bytes_written += buffer_.size();
  local_.records_written += buffered_records_;
  file_bytes_ += buffer_.size();
  buffer_.clear();
  buffered_records_ = 0;
  return 0;
}

void TelemetryLogger::sync_now(std::int64_t now_ns) {
  if (fd_ < 0) return;
  std::array<std::byte, kSyncPayloadSize> payload{};
  std::memcpy(payload.data(), kSyncMagic.data(), kSyncMagic.size());
  std::memcpy(payload.data() + kSyncMagic.size(), &now_ns, sizeof now_ns);
  const std::uint32_t sync_seq = next_seq_;
  encode_frame(kSyncKind, sync_seq, payload, buffer_);
  last_sync_ns_ = now_ns;
  if (const int err = flush_buffer(); err != 0) {
    enter_degraded(now_ns, err, "write");
    return;
  }
  if (const int err = io_->datasync(fd_); err != 0) {
    enter_degraded(now_ns, err, "fdatasync");
    return;
  }
  ++local_.syncs;
  local_.last_synced_seq = sync_seq;
}

void TelemetryLogger::open_next_file(std::int64_t now_ns) {
  // The directory may have been removed under a running logger (a tidy-up on the ground, a card
  // re-formatted): make it again rather than stay degraded until a restart.
  std::error_code dir_ec;
  std::filesystem::create_directories(config_.dir, dir_ec);
  if (dir_ec) {
    enter_degraded(now_ns, dir_ec.value(), "create directory " + config_.dir);
    return;
  }
  int err = 0;
  const auto free = free_space_bytes(config_.dir, err);
  if (!free) {
    enter_degraded(now_ns, err, "statvfs " + config_.dir);
    return;
  }
  local_.free_bytes = *free;
  if (*free < config_.free_space_floor_bytes) {
    enforce_disk_limits(now_ns);
    if (local_.free_bytes < config_.free_space_floor_bytes) {
      enter_degraded(
          now_ns, ENOSPC,
          fmt::format("free space {} B below floor {} B", local_.free_bytes, config_.free_space_floor_bytes));
      return;
    }
  }
  // EEXIST: a file of this name is left from an earlier run (e.g. the directory came back).
  for (int attempt = 0; attempt < 16; ++attempt, ++part_) {
    path_ = (std::filesystem::path(config_.dir) / log_file_name(config_.file_prefix, run_, part_)).string();
    err = io_->create(path_, fd_);
    if (err != EEXIST) break;
  }
  if (err != 0) {
    fd_ = -1;
    enter_degraded(now_ns, err, "create " + path_);
    return;
  }
  FileHeader h;
  h.run = run_;
  h.part = part_;
  h.start_mono_ns = now_ns;
  if (utc_source_ != UtcSource::none) {
    h.start_utc_ns = now_ns + utc_minus_mono_ns_;
    h.start_utc_source = static_cast<std::uint8_t>(utc_source_);
  }
  h.boot_id = read_boot_id();
  h.kinds = builtin_schema();
  std::vector<std::byte> header;
  encode_header(h, header);
  err = io_->write_all(fd_, header.data(), header.size());
  if (err == 0) err = io_->datasync(fd_);
  if (err == 0) err = io_->sync_dir(config_.dir);
  if (err != 0) {
    enter_degraded(now_ns, err, "write header " + path_);
    return;
  }
  file_bytes_ = header.size();
  local_.bytes_written += header.size();
  file_open_ns_ = now_ns;
  ++local_.files_created;
  local_.current_file = path_;
  if (local_.degraded) {
    local_.degraded = false;
    const std::uint64_t lost = local_.records_discarded - discarded_at_degrade_;
    append_event(now_ns, EventCode::log_resumed, Severity::warning, static_cast<std::int64_t>(lost),
                 fmt::format("resumed, {} records lost", lost));
  }
  enforce_disk_limits(now_ns);
}

void TelemetryLogger::close_file(bool sync) {
  if (fd_ < 0) return;
  if (sync) sync_now(mono_now_ns());
  if (fd_ < 0) return;  // sync_now degraded and closed it
  io_->close(fd_);
  fd_ = -1;
  local_.current_file.clear();
}

void TelemetryLogger::enter_degraded(std::int64_t now_ns, int err, const std::string& what) {
  ++local_.io_errors;
  local_.last_error = fmt::format("{}: {}", what, std::strerror(err));
  if (!local_.degraded) {
    spdlog::error("telemetry degraded: {}", local_.last_error);
    discarded_at_degrade_ = local_.records_discarded;
  }
  local_.degraded = true;
  local_.records_discarded += buffered_records_;
  buffer_.clear();
  buffered_records_ = 0;
  if (fd_ >= 0) {
    io_->close(fd_);
    fd_ = -1;
    ++part_;  // never append to the file that failed
  }
  local_.current_file.clear();
  next_retry_ns_ = now_ns + to_ns(config_.retry_period);
}

void TelemetryLogger::enforce_disk_limits(std::int64_t now_ns) {
  last_limits_check_ns_ = now_ns;
  int err = 0;
  auto files = list_log_files(config_.dir, config_.file_prefix, err);
  if (err != 0) {
    if (fd_ >= 0) enter_degraded(now_ns, err, "list " + config_.dir);
    return;
  }
  if (fd_ >= 0 && std::none_of(files.begin(), files.end(),
                               [&](const LogFileEntry& f) { return f.run == run_ && f.part == part_; })) {
    // The open file was deleted: writes would still succeed, into a file nobody can read. Start a
    // new one (what went into the deleted one since the last check is lost, and counted as such).
    enter_degraded(now_ns, ENOENT, "log file removed " + path_);
    return;
  }
  std::uint64_t total = 0;
  for (const auto& f : files) total += f.size_bytes;
  auto free = free_space_bytes(config_.dir, err);
  local_.free_bytes = free.value_or(0);
  // Oldest first; the open file is never deleted.
  for (const auto& f : files) {
    const bool over_cap = total > config_.total_cap_bytes;
    const bool under_floor = free && local_.free_bytes < config_.free_space_floor_bytes;
    if (!over_cap && !under_floor) break;
    if (f.path == path_ && fd_ >= 0) continue;
    std::error_code ec;
    if (!std::filesystem::remove(f.path, ec) || ec) continue;
    spdlog::info("telemetry: deleted {} ({} B): {}", f.path, f.size_bytes,
                 over_cap ? "total size cap" : "free space floor");
    ++local_.files_deleted;
    total -= f.size_bytes;
    free = free_space_bytes(config_.dir, err);
    local_.free_bytes = free.value_or(0);
  }
  if (fd_ >= 0 && free && local_.free_bytes < config_.free_space_floor_bytes) {
    enter_degraded(
        now_ns, ENOSPC,
        fmt::format("free space {} B below floor {} B", local_.free_bytes, config_.free_space_floor_bytes));
  }
}

void TelemetryLogger::publish_stats() {
  std::lock_guard lock(stats_mutex_);
  published_ = local_;
}

TelemetryStats TelemetryLogger::stats() const {
  TelemetryStats s;
  {
    std::lock_guard lock(stats_mutex_);
    s = published_;
  }
  s.records_pushed = queue_->pushed();
  s.records_dropped = queue_->dropped() + soft_dropped_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace pointing::telemetry
