// SPDX-License-Identifier: Apache-2.0
// Field paths: parsing, resolving on a scenario, setting with type checks and
// removing elements, and every error naming the segment and why.
#include "study/field_path.hpp"

#include <gtest/gtest.h>

#include <string>

#include "ldem/v1/scenario.pb.h"

namespace ldem {
namespace {

v1::FieldValue number(double x) {
  v1::FieldValue v;
  v.set_number(x);
  return v;
}
v1::FieldValue text(const std::string& s) {
  v1::FieldValue v;
  v.set_text(s);
  return v;
}
v1::FieldValue flag(bool b) {
  v1::FieldValue v;
  v.set_flag(b);
  return v;
}

v1::Scenario scenario() {
  v1::Scenario s;
  s.set_name("base");
  v1::Material* ground = s.add_materials();
  ground->set_name("ground");
  ground->set_young_modulus(0.33e9);
  v1::Material* concrete = s.add_materials();
  concrete->set_name("concrete");
  concrete->set_young_modulus(11.3e9);
  v1::MaterialRegion* region = s.add_regions();
  region->set_material("concrete");
  region->mutable_box()->mutable_max()->set_z(24);
  s.mutable_excitations()->Add()->mutable_time_function()->mutable_ricker();
  s.mutable_outputs()->add_snapshot_times(0.1);
  return s;
}

/// The message of setting `path` to `value` on the test scenario.
std::string set_error(const std::string& path, const v1::FieldValue& value) {
  Result<FieldPath> parsed = parse_field_path(path);
  EXPECT_TRUE(parsed.ok()) << parsed.status().message();
  if (!parsed.ok()) return {};
  v1::Scenario s = scenario();
  Status status = set_field(s, parsed.value(), value);
  EXPECT_FALSE(status.ok()) << path;
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  return status.message();
}

TEST(FieldPath, ParsesFieldsIndicesAndKeys) {
  Result<FieldPath> path = parse_field_path("materials[name=concrete].damage.seed");
  ASSERT_TRUE(path.ok()) << path.status().message();
  ASSERT_EQ(path->segments.size(), 3u);
  EXPECT_EQ(path->segments[0].field, "materials");
  EXPECT_EQ(*path->segments[0].key_field, "name");
  EXPECT_EQ(*path->segments[0].key_value, "concrete");
  EXPECT_EQ(path->segments[1].field, "damage");
  EXPECT_FALSE(path->segments[1].selects_element());
  Result<FieldPath> indexed = parse_field_path("regions[12].box.max.z");
  ASSERT_TRUE(indexed.ok());
  EXPECT_EQ(*indexed->segments[0].index, 12u);
  EXPECT_EQ(indexed->segments[0].text(), "regions[12]");
}

TEST(FieldPath, MalformedPathsAreRefusedSayingWhere) {
  for (const char* bad : {"", "a..b", ".a", "a.", "a[", "a[]", "a[x1]", "a[-1]", "a[=v]", "a[k=]",
                          "a]b", "1a", "a[0]b"}) {
    Result<FieldPath> path = parse_field_path(bad);
    EXPECT_FALSE(path.ok()) << "accepted \"" << bad << "\"";
  }
  EXPECT_NE(parse_field_path("a[x1]").status().message().find("decimal digits"), std::string::npos);
  EXPECT_NE(parse_field_path("a[0]b").status().message().find("at 4"), std::string::npos);
}

TEST(FieldPath, SetsNumbersTextsEnumsFlagsAndIntegers) {
  v1::Scenario s = scenario();
  auto set = [&](const std::string& path, const v1::FieldValue& value) {
    Status status = set_field(s, parse_field_path(path).value(), value);
    EXPECT_TRUE(status.ok()) << path << ": " << status.message();
  };
  set("regions[0].box.max.z", number(21.5));
  set("materials[name=concrete].young_modulus", number(5e9));
  set("regions[0].material", text("ground"));
  set("boundaries.z_max", text("BOUNDARY_KIND_FREE"));
  set("regions[0].removed", flag(true));
  set("domain.cells_x", number(40));
  set("materials[name=ground].damage.seed", number(12345));
  set("outputs.snapshot_times[0]", number(0.25));
  set("excitations[0].time_function.sine_burst.frequency", number(40));
  EXPECT_EQ(s.regions(0).box().max().z(), 21.5);
  EXPECT_EQ(s.materials(1).young_modulus(), 5e9);
  EXPECT_EQ(s.regions(0).material(), "ground");
  EXPECT_EQ(s.boundaries().z_max(), v1::BOUNDARY_KIND_FREE);
  EXPECT_TRUE(s.regions(0).removed());
  EXPECT_EQ(s.domain().cells_x(), 40u);
  EXPECT_EQ(s.materials(0).damage().seed(), 12345u);
  EXPECT_EQ(s.outputs().snapshot_times(0), 0.25);
  // Setting a member of a oneof selects it.
  EXPECT_TRUE(s.excitations(0).time_function().has_sine_burst());
  EXPECT_FALSE(s.excitations(0).time_function().has_ricker());
}

TEST(FieldPath, AnUnknownFieldIsNamedWithTheNearestName) {
  const std::string message = set_error("materials[0].youngs_modulus", number(1));
  EXPECT_NE(message.find("unknown field \"youngs_modulus\" in ldem.v1.Material"), std::string::npos)
      << message;
  EXPECT_NE(message.find("did you mean \"young_modulus\""), std::string::npos) << message;
  EXPECT_NE(set_error("zzz", number(1)).find("its fields are name, description"),
            std::string::npos);
}

TEST(FieldPath, AValueOfTheWrongKindIsRefusedNamingBoth) {
  std::string message = set_error("materials[0].young_modulus", text("stiff"));
  EXPECT_NE(message.find("young_modulus is a double field and takes a number, got a text"),
            std::string::npos)
      << message;
  EXPECT_NE(set_error("regions[0].material", number(3)).find("takes a text"), std::string::npos);
  EXPECT_NE(set_error("regions[0].removed", number(1)).find("takes a flag"), std::string::npos);
  EXPECT_NE(set_error("domain.cells_x", number(2.5)).find("whole number"), std::string::npos);
  EXPECT_NE(set_error("domain.cells_x", number(-1)).find("out of range"), std::string::npos);
  EXPECT_NE(set_error("domain.cells_x", number(4294967296.0)).find("out of range"),
            std::string::npos);
  EXPECT_NE(set_error("boundaries.z_max", text("BOUNDARY_KIND_FRE")).find("did you mean"),
            std::string::npos);
  EXPECT_NE(set_error("boundaries.z_max", text("x")).find("is not a value of ldem.v1.BoundaryKind"),
            std::string::npos);
}

TEST(FieldPath, BadSelectorsAreRefusedWithTheReason) {
  std::string message = set_error("regions[3].box.max.z", number(1));
  EXPECT_NE(message.find("regions[3]: index 3 is out of range, regions has 1 element"),
            std::string::npos)
      << message;
  message = set_error("materials[name=steel].young_modulus", number(1));
  EXPECT_NE(message.find("no element of materials has name \"steel\"; there are \"ground\", "
                         "\"concrete\""),
            std::string::npos)
      << message;
  EXPECT_NE(set_error("domain[0].cell_size", number(1)).find("is not a repeated field"),
            std::string::npos);
  EXPECT_NE(set_error("materials.young_modulus", number(1)).find("select an element"),
            std::string::npos);
  EXPECT_NE(set_error("materials[nme=concrete].density", number(1)).find("unknown field \"nme\""),
            std::string::npos);
  EXPECT_NE(set_error("materials[young_modulus=1].density", number(1)).find("not a string field"),
            std::string::npos);
}

TEST(FieldPath, TwoElementsWithTheSameKeyAreAmbiguous) {
  v1::Scenario s = scenario();
  s.add_materials()->set_name("concrete");
  Status status =
      set_field(s, parse_field_path("materials[name=concrete].density").value(), number(1));
  EXPECT_NE(status.message().find("elements 1 and 2 both have name \"concrete\""),
            std::string::npos)
      << status.message();
}

TEST(FieldPath, APathMustEndAtAScalar) {
  EXPECT_NE(set_error("regions[0].box", number(1)).find("is a message (ldem.v1.Box)"),
            std::string::npos);
  EXPECT_NE(set_error("outputs.snapshot_times", number(1)).find("is a repeated field"),
            std::string::npos);
  EXPECT_NE(set_error("name.x", number(1)).find("is a scalar, it has no field x"),
            std::string::npos);
}

TEST(FieldPath, TheIndexedFormNamesTheElementsASelectorPicks) {
  v1::Scenario s = scenario();
  Result<std::string> indexed =
      indexed_path(s, parse_field_path("materials[name=concrete].young_modulus").value());
  ASSERT_TRUE(indexed.ok()) << indexed.status().message();
  EXPECT_EQ(indexed.value(), "materials[1].young_modulus");
  EXPECT_EQ(indexed_path(s, parse_field_path("domain.cell_size").value()).value(),
            "domain.cell_size");
  EXPECT_FALSE(indexed_path(s, parse_field_path("materials[name=x].density").value()).ok());
}

TEST(FieldPath, RemovesOneElementKeepingTheOthersInOrder) {
  v1::Scenario s = scenario();
  s.add_materials()->set_name("infill");
  ASSERT_TRUE(remove_element(s, parse_field_path("materials[name=ground]").value()).ok());
  ASSERT_EQ(s.materials_size(), 2);
  EXPECT_EQ(s.materials(0).name(), "concrete");
  EXPECT_EQ(s.materials(1).name(), "infill");
  ASSERT_TRUE(remove_element(s, parse_field_path("regions[0]").value()).ok());
  EXPECT_EQ(s.regions_size(), 0);
  Status missing = remove_element(s, parse_field_path("regions[0]").value());
  EXPECT_NE(missing.message().find("regions has 0 elements"), std::string::npos);
  Status whole = remove_element(s, parse_field_path("materials").value());
  EXPECT_NE(whole.message().find("must select an element"), std::string::npos);
}

}  // namespace
}  // namespace ldem
