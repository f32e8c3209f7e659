// SPDX-License-Identifier: Apache-2.0
// Scenario files: text format and JSON parse to the same message; syntax and
// schema errors name the source, line and column; files are found by extension.
#include "io/scenario_file.hpp"

#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace ldem {
namespace {

namespace fs = std::filesystem;
using google::protobuf::util::MessageDifferencer;

const fs::path kSmallValid = fs::path(LDEM_TEST_DATA_DIR) / "small_valid.textproto";

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A fresh directory under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  TempDir() {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            (std::string("ldem_scenario_file_test_") + info->name() + "_" +
             std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

TEST(ScenarioFile, LoadsTheSmallValidTextScenario) {
  const Result<v1::Scenario> s = load_scenario(kSmallValid);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_EQ(s->name(), "small_valid");
  EXPECT_EQ(s->domain().cells_x(), 10u);
  EXPECT_DOUBLE_EQ(s->domain().cell_size(), 0.5);
  ASSERT_EQ(s->materials_size(), 1);
  EXPECT_DOUBLE_EQ(s->materials(0).young_modulus(), 0.33e9);
  EXPECT_EQ(s->boundaries().x_max(), v1::BOUNDARY_KIND_ABSORBING);
  EXPECT_TRUE(s->excitations(0).time_function().has_sine_burst());
  EXPECT_EQ(s->outputs().lines(0).count(), 9u);
}

TEST(ScenarioFile, JsonRoundTripParsesTheSame) {
  const Result<v1::Scenario> s = load_scenario(kSmallValid);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  const std::string json = to_json(s.value());
  EXPECT_TRUE(contains(json, "\"cell_size\": 0.5")) << json;
  const Result<v1::Scenario> back = parse_scenario(json, ScenarioFormat::Json, "round.json");
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_TRUE(MessageDifferencer::Equals(s.value(), back.value()));
  // Protobuf's JSON mapping also accepts lowerCamelCase names.
  const Result<v1::Scenario> camel = parse_scenario(
      R"({"name": "x", "domain": {"cellSize": 0.25, "cellsX": 3}})", ScenarioFormat::Json, "c");
  ASSERT_TRUE(camel.ok()) << camel.status().to_string();
  EXPECT_DOUBLE_EQ(camel->domain().cell_size(), 0.25);
  EXPECT_EQ(camel->domain().cells_x(), 3u);
}

TEST(ScenarioFile, JsonFileLoadsByExtension) {
  const Result<v1::Scenario> s = load_scenario(kSmallValid);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  TempDir dir;
  const fs::path p = dir.write("small.JSON", to_json(s.value()));
  const Result<v1::Scenario> back = load_scenario(p);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_TRUE(MessageDifferencer::Equals(s.value(), back.value()));
}

TEST(ScenarioFile, TextRoundTripParsesTheSame) {
  const Result<v1::Scenario> s = load_scenario(kSmallValid);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  const Result<v1::Scenario> back =
      parse_scenario(to_text(s.value()), ScenarioFormat::TextProto, "canonical");
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_TRUE(MessageDifferencer::Equals(s.value(), back.value()));
  // The other text extensions read the same file.
  TempDir dir;
  for (const char* name : {"a.txtpb", "a.pbtxt", "a.txt"}) {
    const Result<v1::Scenario> again = load_scenario(dir.write(name, to_text(s.value())));
    ASSERT_TRUE(again.ok()) << name << ": " << again.status().to_string();
    EXPECT_TRUE(MessageDifferencer::Equals(s.value(), again.value())) << name;
  }
}

TEST(ScenarioFile, SyntaxErrorNamesSourceLineAndColumn) {
  // Line 3 lacks the ':' that a scalar field needs; the parser stops at "0.5".
  const std::string text = "name: \"x\"\ndomain {\n  cell_size 0.5\n}\n";
  const Result<v1::Scenario> s = parse_scenario(text, ScenarioFormat::TextProto, "bad.textproto");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.status().message(), "bad.textproto:3:13: ")) << s.status().message();
  ASSERT_FALSE(s.status().violations().empty());
  EXPECT_EQ(s.status().violations()[0].field, "bad.textproto:3:13");
  EXPECT_FALSE(s.status().violations()[0].reason.empty());
  EXPECT_EQ(s.status().message(), "bad.textproto:3:13: " + s.status().violations()[0].reason);
}

TEST(ScenarioFile, UnclosedBlockIsASyntaxError) {
  const Result<v1::Scenario> s =
      parse_scenario("name: \"x\"\ndomain {\n  cells_x: 2\n", ScenarioFormat::TextProto, "open");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.status().message(), "open:4:1: ")) << s.status().message();
}

TEST(ScenarioFile, UnknownFieldIsAnError) {
  const std::string text = "name: \"x\"\ndomain {\n  cells_x: 2\n  cell_szie: 0.5\n}\n";
  const Result<v1::Scenario> s = parse_scenario(text, ScenarioFormat::TextProto, "typo.textproto");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.status().message(), "typo.textproto:4:")) << s.status().message();
  EXPECT_TRUE(contains(s.status().message(), "cell_szie")) << s.status().message();
  ASSERT_FALSE(s.status().violations().empty());
  EXPECT_TRUE(s.status().violations()[0].field.starts_with("typo.textproto:4:"));
  EXPECT_TRUE(contains(s.status().violations()[0].reason, "did you mean \"cell_size\"?"))
      << s.status().violations()[0].reason;
}

TEST(ScenarioFile, AnUnknownFieldFarFromAnyListsTheMessagesFields) {
  const std::string text = "regions {\n  name: \"trench\"\n}\n";
  const Result<v1::Scenario> s = parse_scenario(text, ScenarioFormat::TextProto, "r.textproto");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.status().message(), "MaterialRegion's fields are material, box, removed"))
      << s.status().message();
}

TEST(ScenarioFile, StringForANumberIsAnError) {
  const std::string text = "domain {\n  cell_size: \"half\"\n}\n";
  const Result<v1::Scenario> s = parse_scenario(text, ScenarioFormat::TextProto, "type.textproto");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.status().message(), "type.textproto:2:")) << s.status().message();
  ASSERT_FALSE(s.status().violations().empty());
  EXPECT_FALSE(s.status().violations()[0].reason.empty());
}

TEST(ScenarioFile, UnknownEnumValueIsAnError) {
  const std::string text = "boundaries {\n  x_min: BOUNDARY_KIND_STICKY\n}\n";
  const Result<v1::Scenario> s = parse_scenario(text, ScenarioFormat::TextProto, "enum.textproto");
  ASSERT_FALSE(s.ok());
  // Protobuf reports the position after the offending value: here the next line.
  EXPECT_TRUE(s.status().message().starts_with("enum.textproto:")) << s.status().message();
  EXPECT_TRUE(contains(s.status().message(), "BOUNDARY_KIND_STICKY")) << s.status().message();
}

TEST(ScenarioFile, NegativeCountIsAnError) {
  const Result<v1::Scenario> s =
      parse_scenario("domain { cells_x: -3 }", ScenarioFormat::TextProto, "neg");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(contains(s.status().message(), "neg:1:")) << s.status().message();
}

TEST(ScenarioFile, JsonUnknownFieldIsAnError) {
  const Result<v1::Scenario> s =
      parse_scenario(R"({"name": "x", "domian": {}})", ScenarioFormat::Json, "typo.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(s.status().message().starts_with("typo.json: ")) << s.status().message();
  EXPECT_TRUE(contains(s.status().message(), "domian")) << s.status().message();
  ASSERT_EQ(s.status().violations().size(), 1u);
  EXPECT_EQ(s.status().violations()[0].field, "typo.json");
  EXPECT_TRUE(contains(s.status().message(), "did you mean \"domain\"?")) << s.status().message();
}

TEST(ScenarioFile, JsonUnknownFieldsInNestedMessagesGetTheirMessagesHint) {
  const Result<v1::Scenario> camel = parse_scenario(R"({"domain": {"cellSize": 1, "celsY": 3}})",
                                                    ScenarioFormat::Json, "camel.json");
  ASSERT_FALSE(camel.ok());
  EXPECT_TRUE(contains(camel.status().message(), "did you mean \"cellsY\"?"))
      << camel.status().message();
  const Result<v1::Scenario> nested = parse_scenario(
      R"({"regions": [{"material": "a"}, {"name": "x"}]})", ScenarioFormat::Json, "n.json");
  ASSERT_FALSE(nested.ok());
  EXPECT_TRUE(
      contains(nested.status().message(), "MaterialRegion's fields are material, box, removed"))
      << nested.status().message();
}

TEST(ScenarioFile, JsonSyntaxErrorIsAnError) {
  const Result<v1::Scenario> s =
      parse_scenario(R"({"name": "x", "domain": {"cell_size": 0.5})", ScenarioFormat::Json, "j");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(s.status().message().starts_with("j: ")) << s.status().message();
  EXPECT_GT(s.status().message().size(), 3u);
}

TEST(ScenarioFile, JsonStringForANumberIsAnError) {
  const Result<v1::Scenario> s =
      parse_scenario(R"({"domain": {"cell_size": "half"}})", ScenarioFormat::Json, "type.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(s.status().message().starts_with("type.json: ")) << s.status().message();
}

TEST(ScenarioFile, MissingFileIsNotFoundNamingThePath) {
  const fs::path p = fs::path(LDEM_TEST_DATA_DIR) / "no_such_scenario.textproto";
  const Result<v1::Scenario> s = load_scenario(p);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
  EXPECT_TRUE(contains(s.status().message(), p.string())) << s.status().message();
}

TEST(ScenarioFile, DirectoryIsUnavailableNamingThePath) {
  TempDir dir;
  const fs::path p = dir.path() / "folder.textproto";
  fs::create_directory(p);
  const Result<v1::Scenario> s = load_scenario(p);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kUnavailable);
  EXPECT_TRUE(contains(s.status().message(), p.string())) << s.status().message();
}

TEST(ScenarioFile, UnknownExtensionIsInvalidArgumentNamingIt) {
  TempDir dir;
  const Result<v1::Scenario> s = load_scenario(dir.write("scenario.yaml", "name: x\n"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.status().message(), ".yaml")) << s.status().message();
  const Result<v1::Scenario> none = load_scenario(dir.write("scenario", "name: x\n"));
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), StatusCode::kInvalidArgument);
}

TEST(ScenarioFile, ErrorsInAFileNameTheFile) {
  TempDir dir;
  const fs::path p = dir.write("broken.textproto", "name: \"x\"\nfoo: 1\n");
  const Result<v1::Scenario> s = load_scenario(p);
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(s.status().message().starts_with(p.string() + ":2:")) << s.status().message();
}

// A link to a device that never ends is read no further than the cap.
TEST(ScenarioFile, AnEndlessFileIsRefusedAfterTheCap) {
  TempDir dir;
  const fs::path p = dir.path() / "zero.textproto";
  fs::create_symlink("/dev/zero", p);
  const Result<v1::Scenario> s = load_scenario(p);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(contains(s.status().message(), p.string() + ": longer than 16 MiB"))
      << s.status().message();
}

}  // namespace
}  // namespace ldem
