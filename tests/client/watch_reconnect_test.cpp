// SPDX-License-Identifier: Apache-2.0
// `ldemctl watch` across a daemon restart: the daemon is stopped while a job
// runs (its worker runs on) and started again on the same address; the watch
// reconnects by itself with from_sequence, loses and repeats no event, and
// reports the job's end.
#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "client/ldemd_fixture.hpp"

namespace {

namespace fs = std::filesystem;
using ldem::testing::field;
using ldem::testing::lines_of;
using ldem::testing::parse_json;

class WatchReconnect : public ldem::testing::RemoteCliTest {
 protected:
  /// Starts `ldemctl ARGS` in the background, stdout and stderr to files.
  pid_t spawn(const std::string& args) {
    const std::string line = std::string(LDEMCTL_PATH) + " --server " + daemon_->address() + " " +
                             args + " >" + (dir_ / "watch.out").string() + " 2>" +
                             (dir_ / "watch.err").string();
    const pid_t pid = fork();
    if (pid == 0) {
      execl("/bin/sh", "sh", "-c", line.c_str(), nullptr);
      _exit(127);
    }
    return pid;
  }

  std::string read(const std::string& name) {
    std::ifstream in(dir_ / name);
    return {std::istreambuf_iterator<char>(in), {}};
  }

  /// Waits until the watcher has printed at least `n` events.
  bool wait_for_events(std::size_t n) {
    for (int i = 0; i < 600; ++i) {
      if (lines_of(read("watch.out")).size() >= n) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }

  int wait_exit(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void check_restart(int stop_signal) {
    start_daemon({"--progress-interval", "0.1", "--checkpoint-interval", "0.5"});
    const auto submitted = ldemctl("submit " + long_scenario(20).string());
    ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
    const std::string job_id = lines_of(submitted.out).front();
    const pid_t watcher = spawn("-o json watch " + job_id + " --retry-for 60s");
    ASSERT_TRUE(wait_for_events(8)) << read("watch.err") << daemon_->log();

    daemon_->stop(stop_signal);
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // the watcher retries meanwhile
    ASSERT_TRUE(daemon_->start()) << daemon_->log();

    const int exit_code = wait_exit(watcher);
    const std::string err = read("watch.err");
    EXPECT_EQ(exit_code, 0) << err << daemon_->log();
    EXPECT_NE(err.find("connection lost"), std::string::npos) << err;
    EXPECT_NE(err.find("reconnected; resuming at event"), std::string::npos) << err;

    // Every event once, in order, through to the job's end.
    const auto lines = lines_of(read("watch.out"));
    ASSERT_FALSE(lines.empty());
    int max_attempt = 0;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      const auto event = parse_json(lines[i]);
      ASSERT_EQ(field(event, "sequence").string_value(), std::to_string(i + 1)) << lines[i];
      max_attempt = std::max(max_attempt, int(field(event, "attempt").number_value()));
    }
    EXPECT_EQ(max_attempt, 1);  // the worker ran on through the restart and was re-adopted
    const auto last = parse_json(lines.back());
    EXPECT_EQ(field(field(last, "outcome"), "state").string_value(), "SUCCEEDED") << lines.back();

    // The same events as a watcher that was never interrupted sees now.
    const auto replay = ldemctl("-o json watch " + job_id);
    EXPECT_EQ(lines_of(replay.out), lines);
  }
};

TEST_F(WatchReconnect, ResumesAfterAGracefulRestartWithoutLosingEvents) { check_restart(SIGTERM); }

TEST_F(WatchReconnect, ResumesAfterTheDaemonIsKilled) { check_restart(SIGKILL); }

TEST_F(WatchReconnect, GivesUpWithExitFourWhenTheDaemonStaysAway) {
  start_daemon();
  const auto submitted = ldemctl("submit " + long_scenario(2000).string());
  const std::string job_id = lines_of(submitted.out).front();
  const pid_t watcher = spawn("watch " + job_id + " --retry-for 2s");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  daemon_->stop(SIGKILL);
  EXPECT_EQ(wait_exit(watcher), 4);
  EXPECT_NE(read("watch.err").find("gave up reconnecting"), std::string::npos) << read("watch.err");
}

}  // namespace
