// SPDX-License-Identifier: Apache-2.0
// Aggregating synthetic member summaries into arrays over the axes and the
// realisations, and the study result file and table they are written to.
#include "study/study_aggregate.hpp"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "io/hdf5_access.hpp"
#include "study/study_result_writer.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

v1::Study study_2x3_by_2() {
  v1::Study study;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(
      R"pb(
        name: "synthetic"
        base { name: "b" }
        axes {
          name: "material"
          field_path: "regions[0].material"
          list {
            values { text: "concrete" }
            values { text: "in,fill" }
          }
        }
        axes {
          name: "depth"
          field_path: "regions[0].box.min.z"
          linear { start: 1 stop: 3 count: 3 }
        }
        realisations: 2
        summaries {
          name: "peak"
          peak_displacement { line: "surface" }
        }
        summaries {
          name: "r_uz"
          reduction_ratio { line: "surface" x_prime_over_lambda_min: 1 x_prime_over_lambda_min: 2 }
        }
        reference {}
      )pb",
      &study));
  return study;
}

TEST(StudyAggregate, ArraysFollowThePlanAndStatisticsRunOverRealisations) {
  const v1::Study study = study_2x3_by_2();
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok());
  const std::vector<SummaryQuantity> quantities = summary_quantities(study);
  ASSERT_EQ(quantities.size(), 3u);
  EXPECT_EQ(quantities[1].name, "r_uz_at_1");
  EXPECT_EQ(quantities[2].name, "r_uz_at_2");
  // Member m has the values m, 10 m, and NaN in its second realisation's third.
  std::vector<std::vector<double>> rows;
  for (const StudyMember& m : plan->members) {
    const double x = static_cast<double>(m.index);
    rows.push_back({x, 10 * x, m.realisation == 1 ? std::numeric_limits<double>::quiet_NaN() : x});
  }
  Result<StudyAggregate> aggregate = aggregate_study(plan.value(), quantities, rows);
  ASSERT_TRUE(aggregate.ok()) << aggregate.status().message();
  ASSERT_EQ(aggregate->statistics[0].size(), 6u);
  for (std::size_t p = 0; p < 6; ++p) {
    const SampleStatistics& s = aggregate->statistics[0][p];
    EXPECT_EQ(s.count, 2u);
    EXPECT_DOUBLE_EQ(s.mean, 2.0 * p + 0.5);
    EXPECT_DOUBLE_EQ(s.std, std::sqrt(0.5));
    EXPECT_DOUBLE_EQ(aggregate->statistics[1][p].mean, 10 * (2.0 * p + 0.5));
    EXPECT_EQ(aggregate->statistics[2][p].count, 1u);
    EXPECT_EQ(aggregate->statistics[2][p].mean, 2.0 * p);
  }
  rows.pop_back();
  EXPECT_FALSE(aggregate_study(plan.value(), quantities, rows).ok());
}

class StudyResultFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ldem_study_result_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(StudyResultFile, HoldsTheAxesTheSummariesOverAxesAndRealisationsAndTheirStatistics) {
  const v1::Study study = study_2x3_by_2();
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok());
  const std::vector<SummaryQuantity> quantities = summary_quantities(study);
  std::vector<std::vector<double>> rows;
  for (const StudyMember& m : plan->members) rows.push_back({1.0 * m.index, 2.0, 3.0});
  Result<StudyAggregate> aggregate = aggregate_study(plan.value(), quantities, rows);
  ASSERT_TRUE(aggregate.ok());
  const fs::path file = dir_ / "study.h5";
  ASSERT_TRUE(write_study_result(file, study, plan.value(), aggregate.value()).ok());
  EXPECT_FALSE(fs::exists(dir_ / "study.h5.partial"));

  Result<hdf5::Handle> h = hdf5::open_result_read_only(file);
  ASSERT_TRUE(h.ok()) << h.status().message();
  std::vector<hsize_t> dims;
  Result<std::vector<double>> peak = hdf5::read_doubles(h->get(), "/summaries/peak", &dims);
  ASSERT_TRUE(peak.ok());
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 3, 2}));
  EXPECT_EQ(peak.value()[7], 7.0);  // row-major: (material 1, depth 0, realisation 1)
  Result<std::vector<double>> mean = hdf5::read_doubles(h->get(), "/statistics/peak/mean", &dims);
  ASSERT_TRUE(mean.ok());
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 3}));
  EXPECT_EQ(mean.value()[5], 10.5);
  for (const char* name : {"count", "std", "cv", "q05", "q50", "q95"}) {
    EXPECT_TRUE(hdf5::exists(h->get(), std::string("/statistics/r_uz_at_2/") + name)) << name;
  }
  Result<std::vector<double>> depth = hdf5::read_doubles(h->get(), "/axes/depth", &dims);
  ASSERT_TRUE(depth.ok());
  EXPECT_EQ(depth.value(), (std::vector<double>{1, 2, 3}));
  Result<std::vector<std::string>> material = hdf5::read_strings(h->get(), "/axes/material");
  ASSERT_TRUE(material.ok());
  EXPECT_EQ(material.value(), (std::vector<std::string>{"concrete", "in,fill"}));
  Result<std::vector<std::string>> names = hdf5::read_strings(h->get(), "/axis_names");
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(names.value(), (std::vector<std::string>{"material", "depth"}));
  Result<std::vector<double>> realisation =
      hdf5::read_doubles(h->get(), "/members/realisation", &dims);
  ASSERT_TRUE(realisation.ok());
  EXPECT_EQ(dims, (std::vector<hsize_t>{12}));

  const std::string csv = study_table_csv(plan.value(), aggregate.value());
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "member,realisation,material,depth,peak,r_uz_at_1,r_uz_at_2");
  EXPECT_NE(csv.find("\n7,1,\"in,fill\",1,7,2,3\n"), std::string::npos) << csv;
}

TEST_F(StudyResultFile, NothingIsLeftWhenTheFileCannotBeWritten) {
  const v1::Study study = study_2x3_by_2();
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok());
  StudyAggregate empty;
  const fs::path file = dir_ / "missing_dir" / "study.h5";
  Status status = write_study_result(file, study, plan.value(), empty);
  EXPECT_EQ(status.code(), StatusCode::kUnavailable);
  EXPECT_NE(status.message().find(file.string()), std::string::npos);
  EXPECT_FALSE(fs::exists(file));
}

}  // namespace
}  // namespace ldem
