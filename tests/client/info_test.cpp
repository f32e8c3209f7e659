// SPDX-License-Identifier: Apache-2.0
// `ldemctl info`: a small run's facts and derived products, for people and as
// JSON; files without /derived and missing files.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "support/ldemctl_runner.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;
using testing::run_ldemctl;

class LdemctlInfo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ldem_info_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    result_ = dir_ / "small.h5";
    const auto run = run_ldemctl("-q run " + std::string(LDEM_TEST_DATA_DIR) +
                                 "/small_valid.textproto --out " + result_.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_, result_;
};

TEST_F(LdemctlInfo, PrintsTheRunAndItsTravelTimesAndFkMaxima) {
  const auto info = run_ldemctl("info " + result_.string());
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_NE(info.output.find("scenario small_valid"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("Arrival times from source"), std::string::npos);
  EXPECT_NE(info.output.find("theory P"), std::string::npos);
  EXPECT_NE(info.output.find("f-k map of line surface"), std::string::npos);
  EXPECT_NE(info.output.find("on the R line"), std::string::npos);
  // One probe, A, and no arc: the note says why v_P against direction is missing.
  EXPECT_NE(info.output.find("needs at least two probes named arc*"), std::string::npos);
}

TEST_F(LdemctlInfo, JsonHoldsTheDerivedProducts) {
  const auto info = run_ldemctl("--format json info " + result_.string(), false);
  ASSERT_EQ(info.exit_code, 0) << info.output;
  EXPECT_EQ(info.output.rfind("{\"ok\": true", 0), 0u) << info.output;
  EXPECT_NE(info.output.find("\"probe\": \"A\""), std::string::npos);
  EXPECT_NE(info.output.find("\"fk\": [{\"line\": \"surface\""), std::string::npos);
  EXPECT_NE(info.output.find("\"direction\": null"), std::string::npos);
}

TEST_F(LdemctlInfo, FileWithoutDerivedSaysSoAndMissingFileIsNotFound) {
  const hid_t file = H5Fopen(result_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  ASSERT_GE(H5Ldelete(file, "/derived", H5P_DEFAULT), 0);
  H5Fclose(file);
  const auto old = run_ldemctl("info " + result_.string());
  EXPECT_EQ(old.exit_code, 0) << old.output;
  EXPECT_NE(old.output.find("no /derived group"), std::string::npos) << old.output;

  const auto missing = run_ldemctl("info " + (dir_ / "none.h5").string());
  EXPECT_EQ(missing.exit_code, 7) << missing.output;
  EXPECT_NE(missing.output.find("none.h5: does not exist"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace ldem
