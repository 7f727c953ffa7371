// TLM-5: kill -9 of a process logging at full rate (and faster) at random times. After each kill the
// reader must recover every record the writer had synced, in order with no gap, and the newest
// recovered record must be less than 1 s older than the moment of the kill.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "daemon/common/mono_clock.hpp"
#include "tests/telemetry/test_util.hpp"

namespace pointing::telemetry {
namespace {

struct SideInfo {
  std::uint32_t last_synced_seq = 0;
  std::uint64_t pushed = 0;
  std::int64_t t_start_ns = 0;  // when the writer started logging
  std::int64_t t_mono_ns = 0;
  bool valid = false;
};

SideInfo read_side(const std::string& path) {
  SideInfo s;
  std::ifstream in(path);
  s.valid = static_cast<bool>(in >> s.last_synced_seq >> s.pushed >> s.t_start_ns >> s.t_mono_ns);
  return s;
}

pid_t spawn_writer(const std::string& exe, const std::string& dir, const std::string& side, int burst) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const std::string b = std::to_string(burst);
    ::execl(exe.c_str(), exe.c_str(), "--dir", dir.c_str(), "--side", side.c_str(), "--burst", b.c_str(),
            "--rotate-bytes", "262144", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

TEST(TelemetryCrash, KillNineLosesNothingSyncedAndLessThanOneSecond) {
  const std::string exe = test::bin_dir() + "/telemetry-stress-writer";
  if (::access(exe.c_str(), X_OK) != 0) GTEST_SKIP() << exe << " not built";
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<int> run_ms(300, 1500);
  const int bursts[] = {1, 1, 4, 20, 1, 4, 20, 1};  // 200 Hz full rate, 4x, 20x (~10k records/s)
  for (int trial = 0; trial < 8; ++trial) {
    test::ScratchDir d;
    const std::string side = d.path() + "/side.txt";
    const std::string dir = d.path() + "/logs";
    const pid_t pid = spawn_writer(exe, dir, side, bursts[trial]);
    ASSERT_GT(pid, 0);
    const int ms = run_ms(rng);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms));
    const std::int64_t t_kill_ns = mono_now_ns();
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "writer exited by itself: status " << status;

    const SideInfo info = read_side(side);
    ASSERT_TRUE(info.valid) << "writer never started logging; trial " << trial;
    const auto rb = test::read_all(test::log_paths(dir));
    // In order and without a gap from seq 0: nothing before the kill point went missing.
    for (std::size_t i = 0; i < rb.seqs.size(); ++i) ASSERT_EQ(rb.seqs[i], i) << "trial " << trial;
    // Everything the writer had synced (as it reported before dying) is there.
    EXPECT_GE(rb.seqs.size(), info.last_synced_seq) << "trial " << trial;
    // Data loss bounded by 1 s: the newest recovered record is recent (or, when nothing reached
    // the disk yet, the writer had been logging for less than that).
    const std::int64_t newest =
        rb.t_mono_ns.empty() ? info.t_start_ns : *std::max_element(rb.t_mono_ns.begin(), rb.t_mono_ns.end());
    const double lost_s = ns_to_s(t_kill_ns - newest);
    EXPECT_LT(lost_s, 1.0) << "trial " << trial << " burst " << bursts[trial];
    // Had the power been cut instead, only synced data would survive: that too is < 1 s old.
    const std::int64_t durable =
        info.last_synced_seq > 0 ? rb.t_mono_ns.at(info.last_synced_seq - 1) : info.t_start_ns;
    const double durable_lost_s = ns_to_s(t_kill_ns - durable);
    EXPECT_LT(durable_lost_s, 1.0) << "trial " << trial << " burst " << bursts[trial];
    // At most a torn tail; never a corrupt region in the middle.
    EXPECT_LE(rb.warnings.size(), 1U) << "trial " << trial;
    std::printf(
        "[ trial %d burst %2d run %4d ms: %zu records in %zu files, synced seq %u, lost %.3f s"
        " (%.3f s if power had been cut) ]\n",
        trial, bursts[trial], ms, rb.seqs.size(), test::log_paths(dir).size(), info.last_synced_seq, lost_s,
        durable_lost_s);
  }
}

}  // namespace
}  // namespace pointing::telemetry
