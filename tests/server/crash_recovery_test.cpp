// SPDX-License-Identifier: Apache-2.0
// Crash safety: ldemd killed with SIGKILL while jobs are queued and running,
// then restarted, keeps every job; the interrupted one resumes from its
// checkpoint and its result is bitwise the same as an uninterrupted run's.
// A graceful SIGTERM re-queues running jobs and exits cleanly.
#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

TEST(CrashRecovery, AfterSigkillEveryJobIsThereAndTheInterruptedOneResumesToTheSameResult) {
  Daemon daemon({"--concurrency", "1", "--checkpoint-interval", "0.2"});
  auto stub = daemon.stub();
  const v1::Scenario long_one = long_scenario(3);
  const v1::Job running = submit(*stub, long_one);
  const v1::Job queued = submit(*stub, small_scenario());
  wait_for_state(*stub, running.job_id(), v1::Job::RUNNING);
  const std::uint64_t checkpoint_step = wait_for_checkpoint(*stub, running.job_id());
  ASSERT_GT(checkpoint_step, 0u);

  EXPECT_EQ(daemon.stop(SIGKILL), 128 + SIGKILL);
  daemon.start();
  stub = daemon.stub();

  const auto after_restart = get_job(*stub, running.job_id());
  ASSERT_TRUE(after_restart);
  ASSERT_TRUE(get_job(*stub, queued.job_id()));
  const v1::Job resumed = wait_for_state(*stub, running.job_id(), v1::Job::SUCCEEDED);
  EXPECT_EQ(resumed.attempt(), 2);
  wait_for_state(*stub, queued.job_id(), v1::Job::SUCCEEDED);

  // The log tells the story: re-queued, resumed at the checkpoint.
  const Watched w = watch(*stub, running.job_id());
  ASSERT_TRUE(w.status.ok());
  bool requeued = false, resumed_at_checkpoint = false;
  std::uint64_t first_step_of_attempt_2 = 0;
  for (const auto& e : w.events) {
    if (e.has_state_change() && e.state_change().state() == v1::Job::QUEUED &&
        e.state_change().message().find("daemon stopped") != std::string::npos) {
      requeued = true;
    }
    if (e.has_state_change() && e.state_change().state() == v1::Job::RUNNING &&
        e.state_change().attempt() == 2 &&
        e.state_change().message().find("checkpoint at step") != std::string::npos) {
      resumed_at_checkpoint = true;
    }
    if (e.has_progress() && e.attempt() == 2 && first_step_of_attempt_2 == 0) {
      first_step_of_attempt_2 = e.progress().step();
    }
  }
  EXPECT_TRUE(requeued);
  EXPECT_TRUE(resumed_at_checkpoint);
  EXPECT_GT(first_step_of_attempt_2, checkpoint_step);  // it did not start again from 0

  // Bitwise the same as a run that was never interrupted; no half-written files.
  const fs::path reference = uninterrupted_result(daemon, long_one);
  EXPECT_EQ(
      shell(kSame + " " + result_of(daemon, running.job_id()).string() + " " + reference.string()),
      0);
  for (const auto& entry : fs::directory_iterator(daemon.data_dir() / "results")) {
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
    if (entry.path().extension() != ".h5") continue;  // the XDMF sidecars
    EXPECT_EQ(shell("h5dump -H " + entry.path().string() + " > /dev/null"), 0) << entry.path();
  }
  EXPECT_FALSE(fs::exists(daemon.data_dir() / "checkpoints" / (running.job_id() + ".ckpt")));
}

TEST(CrashRecovery, AJobInterruptedMoreThanMaxAttemptsTimesFailsWithTheReason) {
  Daemon daemon({"--max-attempts", "1"});
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, long_scenario(20));
  wait_for_step(*stub, job.job_id(), 5);
  daemon.stop(SIGKILL);
  daemon.start();
  stub = daemon.stub();
  const v1::Job failed = wait_for_state(*stub, job.job_id(), v1::Job::FAILED, 10s);
  EXPECT_EQ(failed.failure().reason(), "TOO_MANY_ATTEMPTS");
  EXPECT_NE(failed.failure().message().find("max_attempts is 1"), std::string::npos)
      << failed.failure().message();
}

TEST(CrashRecovery, SigtermStopsCleanlyAndTheRunningJobContinuesAfterTheRestart) {
  Daemon daemon({"--checkpoint-interval", "0.2"});
  auto stub = daemon.stub();
  const v1::Scenario scenario = long_scenario(3);
  const v1::Job job = submit(*stub, scenario);
  wait_for_checkpoint(*stub, job.job_id());
  EXPECT_EQ(daemon.stop(SIGTERM), 0);
  EXPECT_NE(daemon.log_text().find("stopped cleanly"), std::string::npos) << daemon.log_text();

  daemon.start();
  stub = daemon.stub();
  const v1::Job done = wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
  EXPECT_EQ(done.attempt(), 2);
  const Watched w = watch(*stub, job.job_id());
  ASSERT_TRUE(w.status.ok()) << w.status.error_code() << " " << w.status.error_message();
  ASSERT_FALSE(w.events.empty());
  bool shutdown_requeue = false;
  for (const auto& e : w.events) {
    if (e.has_state_change() && e.state_change().state() == v1::Job::QUEUED &&
        e.state_change().message().find("shutting down") != std::string::npos) {
      shutdown_requeue = true;
    }
  }
  EXPECT_TRUE(shutdown_requeue);
  const fs::path reference = uninterrupted_result(daemon, scenario);
  EXPECT_EQ(
      shell(kSame + " " + result_of(daemon, job.job_id()).string() + " " + reference.string()), 0);
}

TEST(CrashRecovery, ASubmittedJobIsDurableTheMomentSubmitReturns) {
  Daemon daemon({"--concurrency", "1"});
  auto stub = daemon.stub();
  submit(*stub, long_scenario(20));
  const v1::Job job = submit(*stub, small_scenario());
  daemon.stop(SIGKILL);  // at once: no time for anything to be flushed later
  daemon.start();
  stub = daemon.stub();
  const auto found = get_job(*stub, job.job_id());
  ASSERT_TRUE(found);
  EXPECT_EQ(found->state(), v1::Job::QUEUED);
}

}  // namespace
}  // namespace ldem::testing
