// SPDX-License-Identifier: Apache-2.0
// Study expansion: member counts and order for product and zip, ranges,
// scale and offset, realisation seeds, the reference, and the limit.
#include "study/study_expansion.hpp"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace ldem {
namespace {

v1::Study parse(const std::string& text) {
  v1::Study study;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &study)) << text;
  return study;
}

constexpr const char* kBase = R"pb(
  name: "s"
  base {
    name: "base"
    materials {
      name: "ground"
      young_modulus: 1e8
      damage { seed: 100 }
    }
    materials { name: "concrete" young_modulus: 1e10 }
    materials {
      name: "rock"
      young_modulus: 1e9
      damage { seed: 7 }
    }
    regions {
      material: "concrete"
      box { max { x: 25.5 z: 24 } }
    }
  }
)pb";

TEST(StudyExpansion, AProductVariesTheLastAxisFastestAndRealisationsFastestOfAll) {
  v1::Study study = parse(std::string(kBase) + R"pb(
    axes {
      name: "depth"
      field_path: "regions[0].box.min.z"
      list {
        values { number: 2.5 }
        values { number: 5 }
        values { number: 7.5 }
      }
      scale: -1
      offset: 24
    }
    axes {
      name: "material"
      field_path: "regions[0].material"
      list {
        values { text: "concrete" }
        values { text: "rock" }
      }
    }
    realisations: 2
  )pb");
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok()) << plan.status().to_string();
  ASSERT_EQ(plan->members.size(), 12u);
  EXPECT_EQ(plan->point_shape, (std::vector<std::size_t>{3, 2}));
  const StudyMember& m = plan->members[7];  // point 3 = (depth 1, material 1), realisation 1
  EXPECT_EQ(m.point, 3u);
  EXPECT_EQ(m.value_index, (std::vector<std::size_t>{1, 1}));
  EXPECT_EQ(m.realisation, 1u);
  EXPECT_EQ(member_label(plan.value(), m), "depth=5 material=\"rock\" realisation=1");
  Result<v1::Scenario> scenario = member_scenario(study, plan.value(), m);
  ASSERT_TRUE(scenario.ok()) << scenario.status().to_string();
  EXPECT_EQ(scenario->regions(0).box().min().z(), 19.0);  // 24 - 5
  EXPECT_EQ(scenario->regions(0).material(), "rock");
  EXPECT_EQ(scenario->name(), "base.m7");
}

TEST(StudyExpansion, ZippedAxesGoTogether) {
  v1::Study study = parse(std::string(kBase) + R"pb(
    combine: COMBINE_ZIP
    axes {
      name: "a"
      field_path: "materials[0].young_modulus"
      linear { start: 1 stop: 3 count: 3 }
    }
    axes {
      name: "b"
      field_path: "materials[1].young_modulus"
      log { start: 1 stop: 100 count: 3 }
    }
  )pb");
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok()) << plan.status().to_string();
  ASSERT_EQ(plan->members.size(), 3u);
  EXPECT_EQ(plan->point_shape, (std::vector<std::size_t>{3}));
  EXPECT_EQ(plan->axes[0].values[1].number(), 2.0);
  EXPECT_NEAR(plan->axes[1].values[1].number(), 10.0, 1e-12);
  EXPECT_EQ(plan->axes[1].values[2].number(), 100.0);  // the end exactly as given
  EXPECT_EQ(plan->members[2].value_index, (std::vector<std::size_t>{2, 2}));
}

TEST(StudyExpansion, ZippedAxesOfDifferentLengthsAreRefusedNamingThem) {
  v1::Study study = parse(std::string(kBase) + R"pb(
    combine: COMBINE_ZIP
    axes {
      name: "a"
      field_path: "name"
      list {
        values { text: "x" }
        values { text: "y" }
      }
    }
    axes {
      name: "b"
      field_path: "name"
      list { values { text: "x" } }
    }
  )pb");
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().violations()[0].field, "axes[1]");
  EXPECT_NE(plan.status().violations()[0].reason.find("zipped axis b has 1 values, axis a has 2"),
            std::string::npos);
}

TEST(StudyExpansion, EachRealisationAddsItsIndexToEveryDamagedMaterialsSeed) {
  v1::Study study = parse(std::string(kBase) + "realisations: 16");
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok());
  ASSERT_EQ(plan->members.size(), 16u);
  for (const StudyMember& m : plan->members) {
    Result<v1::Scenario> s = member_scenario(study, plan.value(), m);
    ASSERT_TRUE(s.ok());
    EXPECT_EQ(s->materials(0).damage().seed(), 100u + m.realisation);
    EXPECT_FALSE(s->materials(1).has_damage());
    EXPECT_EQ(s->materials(2).damage().seed(), 7u + m.realisation);
  }
  Result<v1::Scenario> reference = reference_scenario(study, 5);
  ASSERT_TRUE(reference.ok());
  EXPECT_EQ(reference->materials(0).damage().seed(), 105u);
  EXPECT_EQ(reference->name(), "base.reference.r5");
}

TEST(StudyExpansion, TheReferenceAppliesItsSettingsThenItsRemovals) {
  v1::Study study = parse(std::string(kBase) + R"pb(
    reference {
      settings {
        field_path: "materials[name=ground].young_modulus"
        value { number: 2e8 }
      }
      removals: "regions[material=concrete]"
    }
  )pb");
  Result<v1::Scenario> reference = reference_scenario(study, 0);
  ASSERT_TRUE(reference.ok()) << reference.status().to_string();
  EXPECT_EQ(reference->regions_size(), 0);
  EXPECT_EQ(reference->materials(0).young_modulus(), 2e8);
}

TEST(StudyExpansion, AReferenceThatDoesNotExistIsRefusedNamingIt) {
  v1::Study study = parse(std::string(kBase) + R"pb(reference { removals: "regions[2]" })pb");
  Result<v1::Scenario> reference = reference_scenario(study, 0);
  ASSERT_FALSE(reference.ok());
  EXPECT_EQ(reference.status().violations()[0].field, "reference.removals[0]");
  EXPECT_NE(reference.status().violations()[0].reason.find("index 2 is out of range"),
            std::string::npos);
}

TEST(StudyExpansion, AValueThatCannotBeSetNamesTheAxisTheValueAndThePath) {
  v1::Study study = parse(std::string(kBase) + R"pb(
    axes {
      name: "cells"
      field_path: "domain.cells_x"
      list { values { number: 4.5 } }
    }
  )pb");
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok());
  Result<v1::Scenario> s = member_scenario(study, plan.value(), plan->members[0]);
  ASSERT_FALSE(s.ok());
  const FieldViolation& v = s.status().violations()[0];
  EXPECT_EQ(v.field, "axes[0].field_path");
  EXPECT_NE(v.reason.find("axis cells = 4.5 at domain.cells_x: cells_x: an integer field needs"),
            std::string::npos)
      << v.reason;
}

TEST(StudyExpansion, ABadAxisIsRefusedNamingIt) {
  v1::Study study = parse(std::string(kBase) + R"pb(
    axes {
      name: "bad name"
      field_path: "a..b"
      list {}
    }
    axes {
      name: "l"
      field_path: "name"
      log { start: -1 stop: 10 count: 0 }
    }
    axes {
      name: "m"
      field_path: "name"
      list {
        values { text: "a" }
        values { number: 1 }
      }
      scale: 2
    }
  )pb");
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_FALSE(plan.ok());
  std::string all;
  for (const FieldViolation& v : plan.status().violations())
    all += v.field + ": " + v.reason + "\n";
  // Counting comes first: the empty list and the zero count stop it there.
  EXPECT_NE(all.find("axes[0]: axis bad name has no values"), std::string::npos) << all;
  EXPECT_NE(all.find("axes[1]: axis l has no values"), std::string::npos) << all;
  study.mutable_axes(0)->mutable_list()->add_values()->set_text("x");
  study.mutable_axes(1)->mutable_log()->set_count(2);
  plan = expand_study(study);
  ASSERT_FALSE(plan.ok());
  all.clear();
  for (const FieldViolation& v : plan.status().violations())
    all += v.field + ": " + v.reason + "\n";
  EXPECT_NE(all.find("axes[0].name: must be [A-Za-z0-9_-]+"), std::string::npos) << all;
  EXPECT_NE(all.find("axes[0].field_path: axis bad name: field path \"a..b\", at 2"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("axes[1].log: a log range needs start and stop > 0"), std::string::npos)
      << all;
  EXPECT_NE(all.find("axes[2].list.values[1]: is 1, of another kind"), std::string::npos) << all;
  EXPECT_NE(all.find("axes[2]: axis m: scale and offset apply to numbers only"), std::string::npos)
      << all;
}

TEST(StudyExpansion, AStudyOverTheLimitIsRefusedBeforeAnyValueIsListed) {
  // 10^6 x 10^6 values: counted, never listed.
  v1::Study study = parse(std::string(kBase) + R"pb(
    axes {
      name: "a"
      field_path: "materials[0].young_modulus"
      linear { start: 1 stop: 2 count: 1000000 }
    }
    axes {
      name: "b"
      field_path: "materials[1].young_modulus"
      linear { start: 1 stop: 2 count: 1000000 }
    }
  )pb");
  Result<std::uint64_t> count = count_members(study);
  ASSERT_TRUE(count.ok());
  EXPECT_EQ(count.value(), 1000000000000u);
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_FALSE(plan.ok());
  EXPECT_EQ(plan.status().violations()[0].field, "axes");
  EXPECT_NE(plan.status().violations()[0].reason.find(
                "1000000000000 members, more than the limit of 10000"),
            std::string::npos);
  study.mutable_axes(1)->mutable_linear()->set_count(1);
  study.mutable_axes(0)->mutable_linear()->set_count(100);
  EXPECT_TRUE(expand_study(study, 100).ok());
  EXPECT_FALSE(expand_study(study, 99).ok());
}

TEST(StudyExpansion, WithoutAxesTheStudyIsItsRealisations) {
  v1::Study study = parse(std::string(kBase) + "realisations: 3");
  Result<StudyPlan> plan = expand_study(study);
  ASSERT_TRUE(plan.ok());
  EXPECT_TRUE(plan->point_shape.empty());
  EXPECT_EQ(plan->point_count, 1u);
  EXPECT_EQ(plan->members.size(), 3u);
  EXPECT_EQ(member_label(plan.value(), plan->members[2]), "realisation=2");
}

}  // namespace
}  // namespace ldem
