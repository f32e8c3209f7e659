// SPDX-License-Identifier: Apache-2.0
// The local study runner end to end on a 2 x 2 study of a 351-node lattice:
// members and reference run, summaries computed from their files, the study
// result written, a rerun reusing every member.
#include "study/local_study_run.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/hdf5_access.hpp"
#include "io/study_file.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

class CountingObserver final : public StudyObserver {
 public:
  void on_member(std::size_t, std::size_t total, const std::string&, bool reused) override {
    total_ = total;
    (reused ? reused_ : ran_)++;
  }
  std::size_t total_ = 0, ran_ = 0, reused_ = 0;
};

class LocalStudyRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ldem_local_study_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    Result<v1::Study> study =
        load_study(std::string(LDEM_TEST_DATA_DIR) + "/small_study.textproto");
    ASSERT_TRUE(study.ok()) << study.status().to_string();
    study_ = study.value();
    Result<CheckedStudy> checked = check_study(study_);
    ASSERT_TRUE(checked.ok()) << checked.status().to_string();
    checked_ = checked.value();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  v1::Study study_;
  CheckedStudy checked_;
};

TEST_F(LocalStudyRun, WritesTheStudyResultWithARatioOfOneForTheMemberEqualToTheReference) {
  CountingObserver observer;
  Result<LocalStudyOutcome> outcome = run_study_locally(study_, checked_, {dir_, 1}, observer);
  ASSERT_TRUE(outcome.ok()) << outcome.status().to_string();
  EXPECT_EQ(observer.total_, 5u);
  EXPECT_EQ(outcome->runs, 5u);
  EXPECT_EQ(outcome->reused, 0u);
  EXPECT_TRUE(fs::exists(member_result_path(dir_, 3)));
  EXPECT_TRUE(fs::exists(reference_result_path(dir_, 0)));

  const StudyAggregate& a = outcome->aggregate;
  ASSERT_EQ(a.quantities[1].name, "r_uz_at_0.5");
  // Member 0 is the base, as the reference is: the same run, bit for bit.
  EXPECT_EQ(a.values[1][0], 1.0);
  EXPECT_EQ(a.values[2][0], 1.0);
  // Member 2 has twice the source's amplitude: nearly linear, so about 2.
  EXPECT_NEAR(a.values[1][2], 2.0, 1e-2);
  EXPECT_NEAR(a.values[0][2] / a.values[0][0], 2.0, 1e-2);
  EXPECT_GT(a.values[3][0], 0.0);  // external work
  EXPECT_EQ(a.values[5][0], 0.0);  // no damage, no broken bars

  Result<hdf5::Handle> h = hdf5::open_result_read_only(outcome->result);
  ASSERT_TRUE(h.ok()) << h.status().message();
  for (const SummaryQuantity& q : a.quantities) {
    std::vector<hsize_t> dims;
    Result<std::vector<double>> values =
        hdf5::read_doubles(h->get(), "/summaries/" + q.name, &dims);
    ASSERT_TRUE(values.ok()) << q.name;
    EXPECT_EQ(dims, (std::vector<hsize_t>{2, 2, 1})) << q.name;
    Result<std::vector<double>> mean =
        hdf5::read_doubles(h->get(), "/statistics/" + q.name + "/mean", &dims);
    ASSERT_TRUE(mean.ok()) << q.name;
    EXPECT_EQ(dims, (std::vector<hsize_t>{2, 2})) << q.name;
  }
  std::ifstream csv(outcome->table);
  std::stringstream text;
  text << csv.rdbuf();
  EXPECT_EQ(text.str().substr(0, text.str().find('\n')),
            "member,realisation,amplitude,E,peak_uz,r_uz_at_0.5,r_uz_at_0.8,work,arrival_A,broken");
}

TEST_F(LocalStudyRun, SummariesBeyondTheLineAreUndefined) {
  study_.mutable_summaries(0)->mutable_peak_displacement()->set_x_min(100);  // no point there
  study_.mutable_summaries(1)->mutable_reduction_ratio()->set_x_prime_over_lambda_min(1, 5.0);
  Result<CheckedStudy> checked = check_study(study_);
  ASSERT_TRUE(checked.ok()) << checked.status().to_string();
  CountingObserver observer;
  Result<LocalStudyOutcome> outcome =
      run_study_locally(study_, checked.value(), {dir_, 1}, observer);
  ASSERT_TRUE(outcome.ok()) << outcome.status().to_string();
  const StudyAggregate& a = outcome->aggregate;
  ASSERT_EQ(a.quantities[2].name, "r_uz_at_5");
  EXPECT_TRUE(std::isnan(a.values[0][0]));
  EXPECT_EQ(a.values[1][0], 1.0);
  EXPECT_TRUE(std::isnan(a.values[2][0]));  // the line ends at x'/lambda_min = 0.89
}

TEST_F(LocalStudyRun, ARerunReusesCompleteResultsAndRerunsAnyOther) {
  CountingObserver first;
  ASSERT_TRUE(run_study_locally(study_, checked_, {dir_, 1}, first).ok());
  // A file that is not member 1's result (another member's) is run again.
  fs::copy_file(member_result_path(dir_, 0), member_result_path(dir_, 1),
                fs::copy_options::overwrite_existing);
  CountingObserver second;
  Result<LocalStudyOutcome> outcome = run_study_locally(study_, checked_, {dir_, 1}, second);
  ASSERT_TRUE(outcome.ok()) << outcome.status().to_string();
  EXPECT_EQ(outcome->reused, 4u);
  EXPECT_EQ(outcome->runs, 1u);
}

TEST_F(LocalStudyRun, ACancelledStudyKeepsItsFinishedMembers) {
  std::stop_source stop;
  stop.request_stop();
  CountingObserver observer;
  Result<LocalStudyOutcome> outcome =
      run_study_locally(study_, checked_, {dir_, 1}, observer, stop.get_token());
  ASSERT_FALSE(outcome.ok());
  EXPECT_EQ(outcome.status().code(), StatusCode::kCancelled);
  EXPECT_NE(outcome.status().message().find("reference r0"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "study.h5"));
}

}  // namespace
}  // namespace ldem
