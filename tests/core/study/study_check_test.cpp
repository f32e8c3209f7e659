// SPDX-License-Identifier: Apache-2.0
// The whole-study check: every member validated, problems named by member,
// axis and field, the limit before anything else, summaries on records that
// exist, and the reference.
#include "study/study_check.hpp"

#include <gtest/gtest.h>

#include <string>

#include "io/study_file.hpp"

namespace ldem {
namespace {

v1::Study small_study() {
  Result<v1::Study> study = load_study(std::string(LDEM_TEST_DATA_DIR) + "/small_study.textproto");
  EXPECT_TRUE(study.ok()) << study.status().to_string();
  return study.ok() ? study.value() : v1::Study();
}

std::string all_of(const Status& status) {
  std::string all;
  for (const FieldViolation& v : status.violations()) all += v.field + ": " + v.reason + "\n";
  return all;
}

TEST(StudyCheck, AValidStudyGivesEachMembersSize) {
  Result<CheckedStudy> checked = check_study(small_study());
  ASSERT_TRUE(checked.ok()) << checked.status().to_string();
  ASSERT_EQ(checked->members.size(), 4u);
  ASSERT_EQ(checked->references.size(), 1u);
  EXPECT_EQ(checked->members[0].nodes, 351u);
  EXPECT_GT(checked->members[0].bars, 0u);
  EXPECT_GT(checked->members[0].steps, 0u);
  // A stiffer ground has a shorter stable step: more steps.
  EXPECT_GT(checked->members[1].steps, checked->members[0].steps);
  EXPECT_EQ(checked->quantities.size(), 6u);
}

TEST(StudyCheck, ABadValueNamesTheMemberItsValuesTheFieldAndTheAxis) {
  v1::Study study = small_study();
  study.mutable_axes(1)->mutable_list()->mutable_values(1)->set_number(-5);
  Result<CheckedStudy> checked = check_study(study);
  ASSERT_FALSE(checked.ok());
  EXPECT_EQ(checked.status().code(), StatusCode::kInvalidArgument);
  const std::string all = all_of(checked.status());
  // Members 1 and 3 have E = -5; the validator's field path is the member's.
  EXPECT_NE(all.find("materials[0].young_modulus: member 1 (amplitude=0.002 E=-5): must be > 0"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("(the field axis E sets)"), std::string::npos) << all;
  EXPECT_NE(all.find("member 3 (amplitude=0.004 E=-5)"), std::string::npos) << all;
  EXPECT_EQ(all.find("member 0"), std::string::npos) << all;
}

TEST(StudyCheck, AStudyOverTheLimitIsRefusedBeforeAnyMemberIsChecked) {
  v1::Study study = small_study();
  study.set_realisations(5000);  // 4 x 5000 = 20,000 members
  study.mutable_axes(0)->mutable_list()->mutable_values(0)->set_text("not a number");
  Result<CheckedStudy> checked = check_study(study);
  ASSERT_FALSE(checked.ok());
  ASSERT_EQ(checked.status().violations().size(), 1u) << all_of(checked.status());
  EXPECT_EQ(checked.status().violations()[0].field, "axes");
  EXPECT_NE(checked.status().violations()[0].reason.find("20000 members, more than the limit"),
            std::string::npos);
  EXPECT_TRUE(check_study(study, 20000).status().violations().size() >= 1);
}

TEST(StudyCheck, ASummaryOnALineOrProbeNoMemberHasIsRefused) {
  v1::Study study = small_study();
  study.mutable_summaries(0)->mutable_peak_displacement()->set_line("behind");
  study.mutable_summaries(3)->mutable_arrival_time()->set_probe("B");
  const std::string all = all_of(check_study(study).status());
  EXPECT_NE(all.find("summaries[0]: summary peak_uz reads line \"behind\", which member 0 "
                     "(amplitude=0.002 E=330000000) does not record (outputs.lines)\n"),
            std::string::npos)
      << all;
  // Said once, not for every member.
  EXPECT_EQ(all.find("member 1"), std::string::npos) << all;
  EXPECT_NE(all.find("summary arrival_A reads probe \"B\""), std::string::npos) << all;
}

TEST(StudyCheck, AReductionRatioNeedsAReferenceThatExists) {
  v1::Study study = small_study();
  study.clear_reference();
  std::string all = all_of(check_study(study).status());
  EXPECT_NE(all.find("summaries[1].reduction_ratio: a reduction ratio needs the study's reference"),
            std::string::npos)
      << all;
  study.mutable_reference()->add_removals("regions[0]");
  all = all_of(check_study(study).status());
  EXPECT_NE(all.find("reference.removals[0]: regions[0]: regions[0]: index 0 is out of range, "
                     "regions has 0 elements"),
            std::string::npos)
      << all;
}

TEST(StudyCheck, AnUnknownFieldPathOrAWrongTypeIsNamedWithTheAxis) {
  v1::Study study = small_study();
  study.mutable_axes(1)->set_field_path("materials[name=soil].youngs_modulus");
  std::string all = all_of(check_study(study).status());
  EXPECT_NE(
      all.find("axes[1].field_path: member 0 (amplitude=0.002 E=330000000): axis E = 330000000 "
               "at materials[name=soil].youngs_modulus: youngs_modulus: unknown field"),
      std::string::npos)
      << all;
  study = small_study();
  study.mutable_axes(0)->set_field_path("excitations[name=source].name");
  all = all_of(check_study(study).status());
  EXPECT_NE(all.find("name is a string field and takes a text, got a number"), std::string::npos)
      << all;
  study = small_study();
  study.mutable_axes(0)->set_field_path("excitations[4].amplitude");
  all = all_of(check_study(study).status());
  EXPECT_NE(all.find("excitations[4]: index 4 is out of range, excitations has 1 element"),
            std::string::npos)
      << all;
}

TEST(StudyCheck, TheStudyNeedsANameAndABase) {
  v1::Study study = small_study();
  study.set_name("bad name");
  study.clear_base();
  const std::string all = all_of(check_study(study).status());
  EXPECT_NE(all.find("name: must be [A-Za-z0-9_.-]+"), std::string::npos) << all;
  EXPECT_NE(all.find("base: the base scenario must be set"), std::string::npos) << all;
}

}  // namespace
}  // namespace ldem
