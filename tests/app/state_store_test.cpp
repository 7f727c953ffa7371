// APP-22: the state directory keeps what it could not store (or remove) and does it once the card
// takes writes again; status names what is unsaved.
#include <sys/mount.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "daemon/app/state_store.hpp"

namespace pointing::app {
namespace {

namespace fs = std::filesystem;

class StateDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("state-store-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (read_only_) ::umount2(dir_.c_str(), MNT_DETACH);
    fs::remove_all(dir_);
  }
  // The card remounted read-only, as the kernel does after an ext4 error (errors=remount-ro): a
  // read-only bind mount over the directory, which even root cannot write through.
  bool make_read_only() {
    if (::mount(dir_.c_str(), dir_.c_str(), nullptr, MS_BIND, nullptr) != 0) return false;
    read_only_ = true;
    return ::mount(nullptr, dir_.c_str(), nullptr, MS_BIND | MS_REMOUNT | MS_RDONLY, nullptr) == 0;
  }
  void make_writable() {
    ::umount2(dir_.c_str(), MNT_DETACH);
    read_only_ = false;
  }
  fs::path dir_;
  bool read_only_ = false;
};

TEST_F(StateDir, StoresReadsAndRemoves) {
  StateStore s(dir_.string());
  EXPECT_FALSE(s.read("a.json"));
  EXPECT_EQ(s.store("a.json", "{\"x\":1}"), "");
  EXPECT_EQ(*s.read("a.json"), "{\"x\":1}");
  EXPECT_FALSE(fs::exists(dir_ / "a.json.tmp"));
  EXPECT_TRUE(s.all_saved());
  EXPECT_EQ(s.remove("a.json"), "");
  EXPECT_FALSE(fs::exists(dir_ / "a.json"));
  EXPECT_EQ(s.remove("a.json"), "") << "removing what is not there is no error";
}

TEST_F(StateDir, AFileARefusingCardCannotTakeIsKeptAndStoredWhenItCan) {
  if (!make_read_only()) GTEST_SKIP() << "needs root to bind-mount the directory read-only";
  StateStore s(dir_.string());
  const std::string err = s.store("mag_calibration.json", "calibrated");
  ASSERT_FALSE(err.empty());
  EXPECT_NE(err.find("mag_calibration.json"), std::string::npos) << err;
  EXPECT_NE(err.find("Read-only"), std::string::npos) << err;
  EXPECT_FALSE(s.all_saved());
  EXPECT_EQ(s.status()["unsaved"], nlohmann::json::array({"mag_calibration.json"}));
  EXPECT_EQ(s.status()["store_failures"], 1);

  s.retry();  // still read-only: still unsaved
  EXPECT_FALSE(s.all_saved());
  EXPECT_EQ(s.status()["store_failures"], 2);

  make_writable();
  s.retry();
  EXPECT_TRUE(s.all_saved());
  EXPECT_TRUE(s.status()["unsaved"].empty());
  EXPECT_EQ(*StateStore(dir_.string()).read("mag_calibration.json"), "calibrated")
      << "the next start finds it";
}

TEST_F(StateDir, ANewerTextReplacesTheUnsavedOneAndARemoveDropsIt) {
  if (!make_read_only()) GTEST_SKIP() << "needs root to bind-mount the directory read-only";
  StateStore s(dir_.string());
  EXPECT_FALSE(s.store("pointing_model.json", "first").empty());
  EXPECT_FALSE(s.store("pointing_model.json", "second").empty());
  EXPECT_FALSE(s.store("accel_calibration.json", "accel").empty());
  EXPECT_FALSE(s.remove("accel_calibration.json").empty());  // cleared by the operator meanwhile
  EXPECT_EQ(s.status()["unsaved"].size(), 2U);
  make_writable();
  s.retry();
  EXPECT_TRUE(s.all_saved());
  EXPECT_EQ(*s.read("pointing_model.json"), "second");
  EXPECT_FALSE(s.read("accel_calibration.json"));
}

TEST_F(StateDir, ARemovalTheCardRefusesIsRetriedSoTheNextStartDoesNotReloadIt) {
  StateStore s(dir_.string());
  ASSERT_EQ(s.store("pointing_model.json", "old model"), "");
  if (!make_read_only()) GTEST_SKIP() << "needs root to bind-mount the directory read-only";
  EXPECT_FALSE(s.remove("pointing_model.json").empty());
  EXPECT_FALSE(s.all_saved());
  make_writable();
  s.retry();
  EXPECT_TRUE(s.all_saved());
  EXPECT_FALSE(StateStore(dir_.string()).read("pointing_model.json"));
}

}  // namespace
}  // namespace pointing::app
