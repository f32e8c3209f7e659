// SPDX-License-Identifier: Apache-2.0
// `ldemctl study plan` and `ldemctl study run` end to end on
// tests/data/small_study.textproto (a 2 x 2 study of a 351-node lattice).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/ldemctl_runner.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;
using testing::run_ldemctl;

const std::string kStudy = std::string(LDEM_TEST_DATA_DIR) + "/small_study.textproto";

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class StudyCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ldemctl_study_test_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// The study file with `from` replaced by `to`, written into the temp dir.
  std::string edited(const std::string& from, const std::string& to) {
    std::string text = read_text(kStudy);
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const fs::path path = dir_ / "edited.textproto";
    std::ofstream(path) << text;
    return path.string();
  }
  fs::path dir_;
};

TEST_F(StudyCommand, PlanPrintsTheMembersTheirValuesAndTheEstimate) {
  const auto o = run_ldemctl("study plan " + kStudy, false);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("study small_study: 4 members (2 x 2 points x 1 realisation, full "
                          "product) + 1 reference run"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("amplitude=0.004 E=500000000"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("core-hours"), std::string::npos) << o.output;
}

TEST_F(StudyCommand, PlanAsJsonListsEveryMember) {
  const auto o = run_ldemctl("-o json study plan " + kStudy, false);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_EQ(o.output.find("{\"ok\": true, \"name\": \"small_study\", \"members\": 4"), 0u)
      << o.output;
  EXPECT_NE(o.output.find("\"values\": {\"amplitude\": 0.004, \"E\": 5e+08}"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("\"core_hours_estimate\": "), std::string::npos);
}

TEST_F(StudyCommand, ABadValueExitsThreeNamingTheMemberAndTheField) {
  const auto o = run_ldemctl("study plan " + edited("number: 0.5e9", "number: -1"));
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_NE(o.output.find("the study is invalid"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("materials[0].young_modulus: member 1 (amplitude=0.002 E=-1)"),
            std::string::npos)
      << o.output;
}

TEST_F(StudyCommand, AStudyOverTheMemberLimitIsRefused) {
  const auto o = run_ldemctl("study plan --max-members 3 " + kStudy);
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_NE(o.output.find("4 members, more than the limit of 3"), std::string::npos) << o.output;
}

TEST_F(StudyCommand, RunWritesTheStudyResultAndARerunReusesTheMembers) {
  const std::string out = (dir_ / "out").string();
  auto o = run_ldemctl("study run " + kStudy + " --out " + out + " --threads 1");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("[1/5] reference r0: running"), std::string::npos) << o.output;
  EXPECT_TRUE(fs::exists(fs::path(out) / "study.h5"));
  const std::string csv = read_text(fs::path(out) / "study.csv");
  // Member 0 equals the reference: r_uz is 1 at both positions.
  EXPECT_NE(csv.find("\n0,0,0.002,330000000,"), std::string::npos) << csv;
  const std::string row0 = csv.substr(csv.find("\n0,0,") + 1);
  EXPECT_NE(row0.substr(0, row0.find('\n')).find(",1,1,"), std::string::npos) << row0;
  o = run_ldemctl("-o json study run " + kStudy + " --out " + out, false);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("\"runs\": 0, \"reused\": 5"), std::string::npos) << o.output;
}

TEST_F(StudyCommand, RunNeedsAnOutputDirectory) {
  const auto o = run_ldemctl("study run " + kStudy);
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--out is required"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace ldem
