// TLM-3..TLM-5, TLM-9..TLM-12: the logger thread against a real directory, an injected stalling
// disk, rotation and the size cap, a full filesystem, a vanished directory, SIGHUP reopen.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <sstream>
#include <thread>

#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include "daemon/common/mono_clock.hpp"
#include "daemon/telemetry/format.hpp"
#include "daemon/telemetry/logger.hpp"
#include "daemon/telemetry/schema.hpp"
#include "tests/telemetry/test_util.hpp"

namespace pointing::telemetry {
namespace {

using namespace std::chrono_literals;
using test::ScratchDir;

TelemetryLoggerConfig small_config(const std::string& dir) {
  TelemetryLoggerConfig c;
  c.dir = dir;
  c.fsync_period = 100ms;
  c.poll_period = 5ms;
  c.write_chunk_bytes = 4096;
  c.free_space_floor_bytes = 0;
  c.retry_period = 50ms;
  return c;
}

TickRecord tick(std::uint64_t i) {
  TickRecord t{};
  t.t_mono_ns = mono_now_ns();
  t.tick = i;
  t.err_az_deg = static_cast<float>(i) * 0.001f;
  return t;
}

// Pushes n ticks at about `per_ms` per millisecond; returns the longest single log() call.
std::int64_t push_ticks(TelemetryLogger& logger, std::uint64_t first, std::uint64_t n, int per_ms = 20) {
  std::int64_t worst_ns = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const TickRecord t = tick(first + i);
    const std::int64_t t0 = mono_now_ns();
    logger.log(t);
    worst_ns = std::max(worst_ns, mono_now_ns() - t0);
    if (per_ms > 0 && i % static_cast<std::uint64_t>(per_ms) == 0) std::this_thread::sleep_for(1ms);
  }
  return worst_ns;
}

template <typename Pred>
bool wait_until(Pred p, std::chrono::milliseconds limit = 3000ms) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return p();
}

std::vector<EventRecord> events_in(const std::vector<std::string>& paths) {
  std::vector<EventRecord> out;
  read_log_files(
      paths,
      [&](const RecordView& r) {
        if (r.kind == static_cast<std::uint8_t>(RecordKind::event) &&
            r.payload.size() == sizeof(EventRecord)) {
          EventRecord e;
          std::memcpy(&e, r.payload.data(), sizeof e);
          out.push_back(e);
        }
      },
      nullptr);
  return out;
}

TEST(TelemetryLogger, RejectsBadConfig) {
  ScratchDir d;
  auto c = small_config(d.path());
  c.fsync_period = 1500ms;  // TLM-4: the cadence must bound loss to <= 1 s
  TelemetryLogger a(c);
  EXPECT_FALSE(a.start());
  c = small_config(d.path());
  c.queue_capacity = kMaxQueueCapacity + 1;
  TelemetryLogger b(c);
  EXPECT_FALSE(b.start());
}

TEST(TelemetryLogger, WritesEveryRecordInOrderAndSyncs) {
  ScratchDir d;
  TelemetryLogger logger(small_config(d.path()));
  ASSERT_TRUE(logger.start());
  push_ticks(logger, 0, 3000);
  ImuSample imu;
  imu.gyro_rps = {0.5, 0, 0};
  ASSERT_TRUE(logger.log(make_imu_record(imu, {})));
  std::this_thread::sleep_for(250ms);
  EXPECT_GE(logger.stats().syncs, 1U);  // the cadence syncs without waiting for stop()
  logger.stop();
  const auto s = logger.stats();
  EXPECT_EQ(s.records_dropped, 0U);
  EXPECT_EQ(s.records_pushed, 3001U);
  EXPECT_EQ(s.records_written, 3001U);
  EXPECT_FALSE(s.degraded);
  const auto paths = test::log_paths(d.path());
  ASSERT_EQ(paths.size(), 1U);
  const auto rb = test::read_all(paths);
  EXPECT_TRUE(rb.warnings.empty());
  ASSERT_EQ(rb.seqs.size(), 3001U);
  for (std::size_t i = 0; i < rb.seqs.size(); ++i) ASSERT_EQ(rb.seqs[i], i);
  EXPECT_EQ(rb.kinds.back(), static_cast<std::uint8_t>(RecordKind::imu));
  EXPECT_TRUE(rb.summary.any_sync);
  EXPECT_EQ(rb.summary.last_sync_seq, 3001U);  // stop() syncs everything
}

TEST(TelemetryLogger, EachStartIsANewRunAndNeverAppends) {
  ScratchDir d;
  for (int run = 0; run < 2; ++run) {
    TelemetryLogger logger(small_config(d.path()));
    ASSERT_TRUE(logger.start());
    push_ticks(logger, 0, 10);
    logger.stop();
  }
  int err = 0;
  const auto files = list_log_files(d.path(), "tlm", err);
  ASSERT_EQ(files.size(), 2U);
  EXPECT_EQ(files[0].run, 0U);
  EXPECT_EQ(files[1].run, 1U);
  std::string e;
  const auto h = read_log_header(files[1].path, e);
  ASSERT_TRUE(h.has_value()) << e;
  EXPECT_EQ(h->run, 1U);
  EXPECT_EQ(h->schema_version, kSchemaVersion);
  EXPECT_EQ(h->kinds.size(), builtin_schema().size());
}

// A disk whose writes block until released: a stuck SD card or an overloaded bus.
class StallingIo final : public LogFileIo {
 public:
  void stall(bool on) {
    {
      std::lock_guard l(m_);
      stalled_ = on;
    }
    cv_.notify_all();
  }
  bool blocked() const { return blocked_.load(); }
  int create(const std::string& p, int& fd) override { return posix_.create(p, fd); }
  int write_all(int fd, const void* d, std::size_t n) override {
    std::unique_lock l(m_);
    blocked_ = stalled_;
    cv_.wait(l, [this] { return !stalled_; });
    blocked_ = false;
    l.unlock();
    return posix_.write_all(fd, d, n);
  }
  int datasync(int fd) override { return posix_.datasync(fd); }
  int close(int fd) override { return posix_.close(fd); }
  int sync_dir(const std::string& d) override { return posix_.sync_dir(d); }

 private:
  PosixLogFileIo posix_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stalled_ = false;
  std::atomic<bool> blocked_{false};
};

TEST(TelemetryLogger, StalledDiskDropsAndCountsButNeverBlocksTheProducer) {
  ScratchDir d;
  auto io = std::make_shared<StallingIo>();
  auto c = small_config(d.path());
  c.queue_capacity = 256;
  TelemetryLogger logger(c, io);
  ASSERT_TRUE(logger.start());
  push_ticks(logger, 0, 100);
  io->stall(true);
  ASSERT_TRUE(wait_until([&] {
    push_ticks(logger, 0, 50);
    return io->blocked();
  }));
  const auto before = logger.stats();
  // A 200 Hz loop pushing 5 records per tick while the disk is stuck: at least 400 ms, and until
  // the queue (256 records) has overflowed (at most 3 s; a loaded CI machine sleeps long).
  std::int64_t worst_ns = 0;
  const std::int64_t t_min = mono_now_ns() + 400'000'000;
  const std::int64_t t_max = mono_now_ns() + 3'000'000'000;
  std::uint64_t i = 1000;
  while (mono_now_ns() < t_max &&
         (mono_now_ns() < t_min || logger.stats().records_dropped == before.records_dropped)) {
    for (int k = 0; k < 5; ++k) worst_ns = std::max(worst_ns, push_ticks(logger, i++, 1, 0));
    std::this_thread::sleep_for(5ms);
  }
  const auto during = logger.stats();
  EXPECT_GT(during.records_dropped, before.records_dropped);
  EXPECT_EQ(during.records_written, before.records_written);  // nothing got through
  // The producer never waited on the stalled disk (a blocked push would take >= 400 ms).
  EXPECT_TRUE(io->blocked());
  EXPECT_LT(worst_ns, 20'000'000) << "worst push " << worst_ns << " ns";
  io->stall(false);
  ASSERT_TRUE(wait_until([&] { return logger.stats().records_written > during.records_written; }));
  push_ticks(logger, i, 100);
  logger.stop();
  const auto after = logger.stats();
  // The drop is logged as an event (ULog's dropout message), with the count.
  std::uint64_t logged = 0;
  for (const auto& e : events_in(test::log_paths(d.path())))
    if (e.code == static_cast<std::uint32_t>(EventCode::log_dropout))
      logged += static_cast<std::uint64_t>(e.value);
  EXPECT_EQ(logged, after.records_dropped);
  EXPECT_GT(after.records_written, during.records_written + 100);
}

TEST(TelemetryLogger, RotatesBySizeAndDeletesOldestBeyondTheCap) {
  ScratchDir d;
  auto c = small_config(d.path());
  c.rotate_bytes = 16 * 1024;
  c.total_cap_bytes = 64 * 1024;
  TelemetryLogger logger(c);
  ASSERT_TRUE(logger.start());
  push_ticks(logger, 0, 4000, 5);  // ~570 KB of frames
  logger.stop();
  const auto s = logger.stats();
  int err = 0;
  const auto files = list_log_files(d.path(), "tlm", err);
  ASSERT_GE(files.size(), 3U);
  EXPECT_GT(s.files_deleted, 0U);
  EXPECT_EQ(s.files_created, files.size() + s.files_deleted);
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    total += files[i].size_bytes;
    // The survivors are the newest parts, contiguous: oldest were deleted first.
    EXPECT_EQ(files[i].part, files.back().part - (files.size() - 1 - i));
    EXPECT_LE(files[i].size_bytes,
              c.rotate_bytes + 2 * kFrameOverhead + sizeof(TelemetryRecord) + kSyncPayloadSize);
  }
  EXPECT_GT(files.front().part, 0U);
  EXPECT_LE(total, c.total_cap_bytes + c.rotate_bytes);
  const auto rb = test::read_all(test::log_paths(d.path()));
  EXPECT_TRUE(rb.warnings.empty());
  for (std::size_t i = 1; i < rb.seqs.size(); ++i) ASSERT_EQ(rb.seqs[i], rb.seqs[i - 1] + 1);
  EXPECT_EQ(rb.seqs.back() + 1, s.last_synced_seq);
}

TEST(TelemetryLogger, RotatesByTime) {
  ScratchDir d;
  auto c = small_config(d.path());
  c.rotate_period = 150ms;
  TelemetryLogger logger(c);
  ASSERT_TRUE(logger.start());
  for (int i = 0; i < 50; ++i) {
    push_ticks(logger, static_cast<std::uint64_t>(i), 1);
    std::this_thread::sleep_for(10ms);
  }
  logger.stop();
  EXPECT_GE(test::log_paths(d.path()).size(), 3U);
}

TEST(TelemetryLogger, ReopenStartsANewFile) {
  ScratchDir d;
  TelemetryLogger logger(small_config(d.path()));
  ASSERT_TRUE(logger.start());
  push_ticks(logger, 0, 10);
  logger.reopen();
  ASSERT_TRUE(wait_until([&] { return logger.stats().files_created == 2; }));
  push_ticks(logger, 10, 10);
  logger.stop();
  const auto paths = test::log_paths(d.path());
  ASSERT_EQ(paths.size(), 2U);
  const auto rb = test::read_all(paths);
  EXPECT_TRUE(rb.warnings.empty());
  EXPECT_EQ(rb.seqs.size(), 20U);
}

TEST(TelemetryLogger, VanishedDirectoryDegradesThenIsMadeAgain) {
  ScratchDir d;
  const std::string dir = d.path() + "/logs";
  TelemetryLogger logger(small_config(dir));
  ASSERT_TRUE(logger.start());
  push_ticks(logger, 0, 10);
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(wait_until([&] {
    push_ticks(logger, 0, 1);
    return logger.stats().io_errors > 0;
  }));
  EXPECT_NE(logger.stats().last_error.find("No such file"), std::string::npos) << logger.stats().last_error;
  // Nobody makes the directory again but the logger itself.
  ASSERT_TRUE(wait_until([&] {
    push_ticks(logger, 0, 1);
    return !logger.stats().degraded;
  }));
  push_ticks(logger, 100, 10);
  logger.stop();
  const auto events = events_in(test::log_paths(dir));
  const bool resumed = std::any_of(events.begin(), events.end(), [](const EventRecord& e) {
    return e.code == static_cast<std::uint32_t>(EventCode::log_resumed);
  });
  EXPECT_TRUE(resumed);
}

TEST(TelemetryLogger, DeletedOpenFileIsNoticedAndANewFileStarted) {
  ScratchDir d;
  TelemetryLogger logger(small_config(d.path()));
  ASSERT_TRUE(logger.start());
  push_ticks(logger, 0, 10);
  const std::string first = logger.stats().current_file;
  ASSERT_FALSE(first.empty());
  std::filesystem::remove(first);
  // Writes into the unlinked file would still succeed: only the directory listing shows it gone.
  ASSERT_TRUE(wait_until([&] {
    push_ticks(logger, 0, 1);
    const auto s = logger.stats();
    return !s.current_file.empty() && s.current_file != first && !s.degraded;
  }));
  const auto s = logger.stats();
  EXPECT_NE(s.last_error.find("log file removed"), std::string::npos) << s.last_error;
  push_ticks(logger, 100, 10);
  logger.stop();
  EXPECT_TRUE(std::filesystem::exists(s.current_file));
}

// A filesystem that fills up: a 256 KiB tmpfs mounted for the test (we are root in CI), or, where
// mounting is refused, RLIMIT_FSIZE (writes fail with EFBIG; SIGXFSZ ignored by start()).
class FullDisk {
 public:
  explicit FullDisk(const std::string& dir) : dir_(dir) {
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=256k") == 0;
    if (!mounted_) {
      ::getrlimit(RLIMIT_FSIZE, &saved_);
      rlimit small = saved_;
      small.rlim_cur = 96 * 1024;
      ::setrlimit(RLIMIT_FSIZE, &small);
    }
  }
  ~FullDisk() { release(); }
  bool mounted() const { return mounted_; }
  // Makes room again: the ground team deletes files / the limit is lifted.
  void make_room() {
    if (!mounted_) ::setrlimit(RLIMIT_FSIZE, &saved_);
  }
  void release() {
    if (mounted_) {
      ::umount2(dir_.c_str(), MNT_DETACH);
      mounted_ = false;
    } else {
      ::setrlimit(RLIMIT_FSIZE, &saved_);
    }
  }

 private:
  std::string dir_;
  bool mounted_ = false;
  rlimit saved_{};
};

TEST(TelemetryLogger, FullFilesystemIsReportedAndTheProducerIsUnaffected) {
  ScratchDir d;
  FullDisk disk(d.path());
  std::cout << (disk.mounted() ? "[ using a 256 KiB tmpfs ]\n" : "[ mount refused: using RLIMIT_FSIZE ]\n");
  auto c = small_config(d.path());
  c.total_cap_bytes = 1ULL << 30;  // the cap must not save us here: the disk itself is full
  TelemetryLogger logger(c);
  ASSERT_TRUE(logger.start());
  const std::int64_t worst = push_ticks(logger, 0, 6000, 10);  // ~850 KB: more than fits
  ASSERT_TRUE(wait_until([&] { return logger.stats().degraded; }));
  const auto s = logger.stats();
  EXPECT_GT(s.io_errors, 0U);
  EXPECT_TRUE(s.last_error.find("space") != std::string::npos ||
              s.last_error.find("too large") != std::string::npos)
      << s.last_error;
  EXPECT_LT(worst, 20'000'000);
  EXPECT_EQ(s.records_pushed + s.records_dropped, 6000U);  // every log() returned
  // Room again: logging resumes into a new file without a restart.
  disk.make_room();
  if (disk.mounted()) {
    for (const auto& p : test::log_paths(d.path())) std::filesystem::remove(p);
  }
  ASSERT_TRUE(wait_until([&] {
    push_ticks(logger, 0, 5);
    return !logger.stats().degraded;
  }));
  logger.stop();
  EXPECT_FALSE(logger.stats().degraded);
}

TEST(TelemetryLogger, FreeSpaceFloorDeletesOldestThenDegrades) {
  ScratchDir d;
  FullDisk disk(d.path());
  if (!disk.mounted()) GTEST_SKIP() << "needs a tmpfs mount (not root?)";
  auto c = small_config(d.path());
  c.rotate_bytes = 32 * 1024;
  c.free_space_floor_bytes = 96 * 1024;
  TelemetryLogger logger(c);
  ASSERT_TRUE(logger.start());
  push_ticks(logger, 0, 3000, 5);
  std::this_thread::sleep_for(200ms);
  const auto s = logger.stats();
  EXPECT_GT(s.files_deleted, 0U);  // made room by deleting the oldest parts
  int err = 0;
  const auto free = free_space_bytes(d.path(), err);
  ASSERT_TRUE(free.has_value());
  // Never written much below the floor: at most a rotation's worth of data past it.
  EXPECT_GT(*free + c.rotate_bytes + 16 * 1024, c.free_space_floor_bytes);
  logger.stop();
}

}  // namespace
}  // namespace pointing::telemetry

namespace pointing::telemetry {
namespace {

// TLM-12: events reach the journal (spdlog) from the logger thread, with their text.
TEST(TelemetryLogger, EventsAreCopiedToSpdlogByTheLoggerThread) {
  auto stream = std::make_shared<std::ostringstream>();
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(*stream);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", sink));
  {
    ScratchDir d;
    TelemetryLogger logger(small_config(d.path()));
    ASSERT_TRUE(logger.start());
    ASSERT_TRUE(logger.log(
        make_event_record(mono_now_ns(), {}, EventCode::fault, Severity::error, 17, "servo status timeout")));
    logger.stop();
  }
  spdlog::set_default_logger(previous);
  EXPECT_NE(stream->str().find("servo status timeout"), std::string::npos) << stream->str();
  EXPECT_NE(stream->str().find("value=17"), std::string::npos) << stream->str();
  // Named, not numbered.
  EXPECT_NE(stream->str().find("event fault value=17"), std::string::npos) << stream->str();
  EXPECT_EQ(stream->str().find("code="), std::string::npos) << stream->str();
}

}  // namespace
}  // namespace pointing::telemetry
