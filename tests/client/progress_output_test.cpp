// SPDX-License-Identifier: Apache-2.0
// What `watch` and `run` show: a live bar (carriage returns, percentage,
// simulated time, rate, ETA, energies) under a pseudo-terminal, made with
// util-linux's `script`; plain timestamped lines in a pipe.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "client/ldemd_fixture.hpp"

namespace {

using ldem::testing::Captured;
using ldem::testing::lines_of;
using ldem::testing::run_shell;

class ProgressOutput : public ldem::testing::RemoteCliTest {
 protected:
  /// `ldemctl ARGS` with its output on a pseudo-terminal; what it printed.
  Captured on_terminal(const std::string& args) {
    const std::string server = daemon_ ? "--server " + daemon_->address() + " " : "";
    return run_shell(
        "script -qefc '" + std::string(LDEMCTL_PATH) + " " + server + args + "' /dev/null", dir_);
  }

  std::string finished_job() {
    start_daemon({"--progress-interval", "0.05"});
    const Captured c = ldemctl("submit -w " + long_scenario(3.0).string());
    EXPECT_EQ(c.exit_code, 0) << c.err;
    return lines_of(c.out).front();
  }
};

const std::regex kLiveBar(
    R"(\r\[[#.]{28}\] +[0-9.]+%  t [0-9.e+-]+/[0-9.e+-]+ s  [0-9.e+-]+ bar/s  ETA +[0-9.]+ s  Ek [0-9.e+-]+ J  Ee [0-9.e+-]+ J  res )");
const std::regex kPlainLine(
    R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ step \d+/\d+ t=[0-9.e+-]+ s \([0-9.]+%\) .* ETA [0-9.]+ s kinetic=.* residual=)");

TEST_F(ProgressOutput, WatchDrawsALiveBarOnATerminal) {
  const std::string job_id = finished_job();
  const Captured c = on_terminal("watch " + job_id);
  EXPECT_EQ(c.exit_code, 0) << c.out;
  EXPECT_TRUE(std::regex_search(c.out, kLiveBar)) << c.out;
  EXPECT_NE(c.out.find("100.0%"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("job " + job_id + " SUCCEEDED"), std::string::npos) << c.out;
}

TEST_F(ProgressOutput, WatchPrintsTimestampedLinesInAPipe) {
  const std::string job_id = finished_job();
  const Captured c = ldemctl("watch " + job_id + " 2>&1 | cat");
  EXPECT_EQ(c.out.find('\r'), std::string::npos) << c.out;
  EXPECT_EQ(c.out.find("\x1b["), std::string::npos) << c.out;
  int progress_lines = 0;
  for (const std::string& line : lines_of(c.out)) {
    EXPECT_TRUE(std::regex_search(line, std::regex(R"(^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ )")))
        << line;
    progress_lines += std::regex_search(line, kPlainLine);
  }
  EXPECT_GE(progress_lines, 1) << c.out;
  EXPECT_NE(c.out.find("step 4710/4710"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("job " + job_id + ": RUNNING"), std::string::npos) << c.out;
}

TEST_F(ProgressOutput, RunDrawsTheSameBarOnATerminalAndLinesInAPipe) {
  const std::string scenario = long_scenario(3.0).string();
  const Captured tty =
      on_terminal("run --threads 1 " + scenario + " --out " + (dir_ / "a.h5").string());
  EXPECT_EQ(tty.exit_code, 0) << tty.out;
  EXPECT_TRUE(std::regex_search(tty.out, kLiveBar)) << tty.out;
  const Captured pipe =
      ldemctl("run --threads 1 " + scenario + " --out " + (dir_ / "b.h5").string() + " 2>&1 | cat");
  EXPECT_EQ(pipe.out.find('\r'), std::string::npos) << pipe.out;
  EXPECT_TRUE(
      std::regex_search(pipe.out, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ step 4710/4710)")))
      << pipe.out;
}

}  // namespace
