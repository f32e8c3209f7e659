// SPDX-License-Identifier: Apache-2.0
// ldemctl as a user meets it: exit codes, messages naming the field, and no
// result file unless the run completed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "support/ldemctl_runner.hpp"

namespace {

namespace fs = std::filesystem;

using Outcome = ldem::testing::CliOutcome;
using ldem::testing::run_ldemctl;

class LdemctlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ldemctl_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  std::string valid() {
    std::ifstream in(std::string(LDEM_TEST_DATA_DIR) + "/small_valid.textproto");
    return {std::istreambuf_iterator<char>(in), {}};
  }
  fs::path dir_;
};

TEST_F(LdemctlTest, RunWritesTheResultFileAndExitsZero) {
  const fs::path out = dir_ / "out.h5";
  const Outcome o =
      run_ldemctl("run " + (std::string(LDEM_TEST_DATA_DIR) + "/small_valid.textproto") +
                  " --out " + out.string());
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

TEST_F(LdemctlTest, InvalidScenariosExitThreeNameTheFieldAndWriteNothing) {
  struct Bad {
    const char* what;
    std::string from, to, field;
  };
  const std::vector<Bad> cases = {
      {"negative cell size", "cell_size: 0.5", "cell_size: -0.5", "domain.cell_size"},
      {"zero cells", "cells_x: 10", "cells_x: 0", "domain.cells_x"},
      {"probe outside", "point { x: 4.75 y: 0.25 z: 2.75 }", "point { x: 47.5 y: 0.25 z: 2.75 }",
       "outputs.probes[0].point"},
      {"unstable fixed dt", "end_time: 0.05", "end_time: 0.05 fixed_dt: 0.01", "time.fixed_dt"},
      {"burst ends before it starts", "start_time: 0.02 end_time: 0.12",
       "start_time: 0.02 end_time: 0.01", "excitations[0].time_function.sine_burst.end_time"},
      {"nu = 0.5", "poisson_ratio: 0.25", "poisson_ratio: 0.5", "materials[0].poisson_ratio"},
  };
  for (const Bad& b : cases) {
    std::string text = valid();
    const auto at = text.find(b.from);
    ASSERT_NE(at, std::string::npos) << b.what;
    text.replace(at, b.from.size(), b.to);
    const fs::path scenario = write("bad.textproto", text);
    const fs::path out = dir_ / "bad.h5";
    const Outcome o = run_ldemctl("run " + scenario.string() + " --out " + out.string());
    EXPECT_EQ(o.exit_code, 3) << b.what << "\n" << o.output;
    EXPECT_NE(o.output.find(b.field), std::string::npos) << b.what << "\n" << o.output;
    EXPECT_FALSE(fs::exists(out)) << b.what;
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << b.what;
  }
}

TEST_F(LdemctlTest, SyntaxErrorShowsFileLineAndColumn) {
  const fs::path scenario = write("broken.textproto", "name: \"x\"\ndomain {\n  cells_x: ten\n}\n");
  const Outcome o = run_ldemctl("validate " + scenario.string());
  EXPECT_EQ(o.exit_code, 3) << o.output;
  EXPECT_NE(o.output.find("broken.textproto:3:"), std::string::npos) << o.output;
}

TEST_F(LdemctlTest, MissingScenarioExitsSevenAndBadFlagsExitTwo) {
  EXPECT_EQ(run_ldemctl("validate " + (dir_ / "nope.textproto").string()).exit_code, 7);
  EXPECT_EQ(run_ldemctl("run").exit_code, 2);
  EXPECT_EQ(run_ldemctl("frobnicate").exit_code, 2);
}

TEST_F(LdemctlTest, UsageErrorsSayErrorAndAnUnknownCommandGetsTheNearest) {
  Outcome o = run_ldemctl("sbumit x.textproto");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.output.rfind("error: unknown command \"sbumit\"; did you mean \"submit\"?", 0), 0u)
      << o.output;
  EXPECT_NE(o.output.find("Commands: submit, watch"), std::string::npos) << o.output;
  o = run_ldemctl("frobnicate");
  EXPECT_EQ(o.output.find("did you mean"), std::string::npos) << o.output;
  // The old `run SCENARIO -o FILE` is refused with where the file goes now, and writes nothing.
  const fs::path old = dir_ / "old_spelling.h5";
  o = run_ldemctl("run " + std::string(LDEM_TEST_DATA_DIR) + "/small_valid.textproto -o " +
                  old.string());
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("-o is the output format, table or json"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("--out FILE"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(old));
  o = run_ldemctl("run");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.output.rfind("error: ", 0), 0u) << o.output;
  EXPECT_NE(o.output.find("Run ldemctl run --help"), std::string::npos) << o.output;
}

TEST_F(LdemctlTest, ValidateJsonIsOneObjectWithTheDerivedCounts) {
  const Outcome o = run_ldemctl("--format json validate " + std::string(LDEM_TEST_DATA_DIR) +
                                "/small_valid.textproto");
  EXPECT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("\"nodes\": 351"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("\"bars\": 1790"), std::string::npos) << o.output;
}

TEST_F(LdemctlTest, InterruptedRunExitsSixAndLeavesNoFile) {
  // A run long enough to interrupt: the small scenario for 200 s of simulated time.
  std::string text = valid();
  text.replace(text.find("end_time: 0.05"), 14, "end_time: 200");
  text.replace(text.find("snapshot_times: 0.04"), 20, "");
  text.replace(text.find("snapshot_times: 0.02"), 20, "");
  const fs::path scenario = write("long.textproto", text);
  const fs::path out = dir_ / "long.h5";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(LDEMCTL_PATH, LDEMCTL_PATH, "-q", "run", scenario.c_str(), "--out", out.c_str(), nullptr);
    _exit(127);
  }
  // Wait until the run is under way (its partial file exists), then interrupt.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(out.string() + ".partial") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(fs::exists(out.string() + ".partial"));
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 6);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
}

}  // namespace
