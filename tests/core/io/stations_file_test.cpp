// SPDX-License-Identifier: Apache-2.0
// Outputs.stations_file: a CSV or a SPECFEM-style STATIONS file becomes the
// scenario's probes, names kept, when the scenario file is read; bad files
// are refused naming the file and line; the validator refuses the field unread.
#include "io/stations_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "support/scenario_files.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

class StationsFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ldem_stations_test_" + std::to_string(getpid()));
    fs::create_directories(dir_ / "receivers");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const fs::path& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  // small_valid (top at z = 3 m) with its one probe and the stations file `name`.
  fs::path scenario_with(const std::string& name) {
    v1::Scenario s = small_valid();
    s.mutable_outputs()->set_stations_file(name);
    write("scenario.textproto", to_text(s));
    return dir_ / "scenario.textproto";
  }
  fs::path dir_;
};

TEST_F(StationsFile, ACsvAddsItsReceiversInOrderWithTheirNames) {
  // With the byte-order mark a spreadsheet's "CSV UTF-8" starts with.
  write("receivers/line.csv",
        "\xEF\xBB\xBFname,x,y,z\n# receivers along the surface\nR1,1.0,0,3\nR2, 2.5 ,0.25,2\n");
  const Result<v1::Scenario> s = load_scenario(scenario_with("receivers/line.csv"));
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  EXPECT_TRUE(s->outputs().stations_file().empty());
  ASSERT_EQ(s->outputs().probes_size(), 3);  // small_valid's A, then the file's
  EXPECT_EQ(s->outputs().probes(1).name(), "R1");
  EXPECT_EQ(s->outputs().probes(2).name(), "R2");
  EXPECT_EQ(s->outputs().probes(2).point().x(), 2.5);
  EXPECT_EQ(s->outputs().probes(2).point().y(), 0.25);
  EXPECT_EQ(s->outputs().probes(2).point().z(), 2.0);
  EXPECT_TRUE(validate(s.value()).ok());
}

TEST_F(StationsFile, AStationsFilePlacesEachReceiverItsBurialBelowTheTop) {
  write("STATIONS", "X20  DB  0.25  4.0  0.0  0.0\nX21  DB  0.0  4.5  7.0  1.5\n");
  const Result<v1::Scenario> s = load_scenario(scenario_with("STATIONS"));
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  ASSERT_EQ(s->outputs().probes_size(), 3);
  const v1::PointProbe& x20 = s->outputs().probes(1);
  EXPECT_EQ(x20.name(), "X20");
  EXPECT_EQ(x20.point().x(), 4.0);  // the fourth column is x ("longitude")
  EXPECT_EQ(x20.point().y(), 0.25);
  EXPECT_EQ(x20.point().z(), 3.0);                     // the top: origin 0 + 6 cells of 0.5 m
  EXPECT_EQ(s->outputs().probes(2).point().z(), 1.5);  // 1.5 m down; elevation ignored
}

TEST_F(StationsFile, BadFilesAreRefusedNamingTheFileAndLine) {
  write("bad.csv", "name,x,y,z\nR1,1,0,3\nR2,1,zero,3\n");
  Result<v1::Scenario> s = load_scenario(scenario_with("bad.csv"));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(s.status().reason(), "STATIONS_FILE");
  EXPECT_NE(s.status().message().find("bad.csv:3: x, y and z must be numbers"), std::string::npos)
      << s.status().message();
  write("noheader.csv", "R1,1,0,3\n");
  s = load_scenario(scenario_with("noheader.csv"));
  EXPECT_NE(s.status().message().find("noheader.csv:1: the header must be name,x,y,z"),
            std::string::npos)
      << s.status().message();
  write("STATIONS", "X20 DB 0.25 4.0 0.0\n");
  s = load_scenario(scenario_with("STATIONS"));
  EXPECT_NE(s.status().message().find("STATIONS:1: 6 fields"), std::string::npos)
      << s.status().message();
  s = load_scenario(scenario_with("missing.csv"));
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
  EXPECT_NE(s.status().message().find("outputs.stations_file: "), std::string::npos);
}

TEST_F(StationsFile, TheValidatorRefusesAFileLeftUnread) {
  v1::Scenario s = small_valid();
  s.mutable_outputs()->set_stations_file("STATIONS");
  const Result<Model> m = validate(s);
  ASSERT_FALSE(m.ok());
  EXPECT_NE(
      m.status().to_string().find("outputs.stations_file: is read where the scenario file is"),
      std::string::npos)
      << m.status().to_string();
}

}  // namespace
}  // namespace ldem
