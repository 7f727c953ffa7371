// APP-21: the sky alignment's syncs and model survive a restart through the state directory, a
// refused sync changes nothing, and a damaged file is refused naming the culprit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "daemon/app/alignment_service.hpp"
#include "daemon/app/state_file.hpp"
#include "daemon/common/angles.hpp"

namespace pointing::app {
namespace {

// A sync where the estimate's heading is off by `offset_deg`: the boresight really points at (az, el).
SyncRecord sync_at(double az_deg, double el_deg, double offset_deg, const char* name) {
  SyncRecord r;
  r.sync.true_azel = {az_deg * kDegToRad, el_deg * kDegToRad};
  r.sync.q_raw_elev_to_ned =
      Eigen::Quaterniond(Eigen::AngleAxisd((az_deg - offset_deg) * kDegToRad, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(el_deg * kDegToRad, Eigen::Vector3d::UnitY()));
  r.name = name;
  r.utc_ns = 1'800'000'000'000'000'000;
  return r;
}

class Alignment : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("pointingd-alignment-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(Alignment, SyncsSurviveARestart) {
  StateStore store(dir_.string());
  AlignmentService a(store);
  EXPECT_FALSE(a.load_stored());
  for (auto r : {sync_at(100, 10, 3.0, "sun"), sync_at(200, 40, 3.0, "vega")}) {
    auto fit = a.fit_with(r, std::nullopt);
    ASSERT_TRUE(fit) << fit.error();
    ASSERT_EQ(a.accept(r, *fit, std::nullopt), "");
  }
  EXPECT_NEAR(a.model().az_offset_rad * kRadToDeg, 3.0, 1e-6);
  EXPECT_EQ(a.status()["syncs"], 2);
  EXPECT_EQ(a.status()["model"]["terms"], "offsets");
  EXPECT_TRUE(a.status()["model"]["rms_residual_deg"].is_number());
  EXPECT_EQ(a.status()["model"]["residuals"][1]["name"], "vega");

  StateStore restarted_store(dir_.string());
  AlignmentService restarted(restarted_store);
  auto loaded = restarted.load_stored();
  ASSERT_TRUE(loaded);
  EXPECT_NEAR(loaded->az_offset_rad * kRadToDeg, 3.0, 1e-6);
  EXPECT_EQ(restarted.status()["syncs"], 2);

  ASSERT_EQ(restarted.clear(), "");
  EXPECT_FALSE(std::filesystem::exists(restarted.path()));
  EXPECT_EQ(restarted.model().az_offset_rad, 0.0);
  EXPECT_TRUE(restarted.status()["model"].is_null());
  StateStore after_clear(dir_.string());
  EXPECT_FALSE(AlignmentService(after_clear).load_stored());
}

TEST_F(Alignment, ARefusedSyncChangesNothing) {
  StateStore store(dir_.string());
  AlignmentService a(store);
  const auto first = sync_at(100, 20, 1.0, "sun");
  auto fit = a.fit_with(first, std::nullopt);
  ASSERT_TRUE(fit);
  ASSERT_EQ(a.accept(first, *fit, std::nullopt), "");
  // Asking for collimation with a second sync at the same elevation: refused.
  auto refused = a.fit_with(sync_at(220, 20, 1.0, "vega"), control::ModelTerms::full);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("collimation"), std::string::npos) << refused.error();
  EXPECT_EQ(a.status()["syncs"], 1);
  EXPECT_EQ(a.status()["model"]["terms"], "heading");
}

TEST_F(Alignment, ADamagedFileIsRefusedNamingTheCulprit) {
  ASSERT_EQ(store_state_file(dir_.string(), (dir_ / "pointing_model.json").string(),
                             R"({"format":"pointingd pointing model","version":1,"terms":"auto",
                                 "syncs":[{"q_raw_elev_to_ned_wxyz":[1,0,0,0],"true_az_deg":"north",
                                           "true_el_deg":10}]})"),
            "");
  StateStore store(dir_.string());
  AlignmentService a(store);
  EXPECT_FALSE(a.load_stored());
  const std::string why = a.status()["last_result"];
  EXPECT_NE(why.find("sync 1"), std::string::npos) << why;
  EXPECT_NE(why.find("true_az_deg"), std::string::npos) << why;
  EXPECT_THROW(parse_alignment("{}"), std::runtime_error);
  EXPECT_THROW(parse_alignment("not json"), std::runtime_error);
}

}  // namespace
}  // namespace pointing::app
