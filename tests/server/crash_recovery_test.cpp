// SPDX-License-Identifier: Apache-2.0
// Restarts that do not cost jobs: ldemd killed with SIGKILL or stopped with
// SIGTERM while jobs run leaves their workers running; the restarted daemon
// re-adopts them and they finish their attempt, with every event once and a
// result bitwise the same as an uninterrupted run's. A worker that ended
// while no daemon watched has its outcome taken, or counts as a crash and
// resumes from its checkpoint. With stop_workers_on_shutdown a SIGTERM
// re-queues the running jobs instead.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

// The job's whole event log: sequences 1, 2, ... without gaps, after the
// submit all in attempt 1, progress steps rising (nothing read twice from a
// spool), and no re-queue.
void expect_one_unbroken_attempt(v1::JobService::Stub& stub, const std::string& job_id) {
  const Watched w = watch(stub, job_id);
  ASSERT_TRUE(w.status.ok()) << w.status.error_code() << " " << w.status.error_message();
  ASSERT_FALSE(w.events.empty());
  EXPECT_EQ(w.events.front().state_change().state(), v1::Job::QUEUED);  // submitted
  std::uint64_t last_step = 0;
  for (std::size_t i = 1; i < w.events.size(); ++i) {
    const v1::JobEvent& e = w.events[i];
    EXPECT_EQ(e.sequence(), i + 1);
    EXPECT_EQ(e.attempt(), 1) << "event " << e.sequence();
    if (e.has_progress()) {
      EXPECT_GT(e.progress().step(), last_step) << "event " << e.sequence() << " repeats a step";
      last_step = e.progress().step();
    }
    if (e.has_state_change()) {
      EXPECT_NE(e.state_change().state(), v1::Job::QUEUED) << e.state_change().message();
    }
  }
  EXPECT_TRUE(w.events.back().has_outcome());
}

void expect_no_leftovers(const Daemon& daemon) {
  for (const char* dir : {"results", "checkpoints"}) {
    for (const auto& entry : fs::directory_iterator(daemon.data_dir() / dir)) {
      EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
      EXPECT_NE(entry.path().extension(), ".events") << entry.path();
      EXPECT_NE(entry.path().extension(), ".ckpt") << entry.path();
    }
  }
}

TEST(CrashRecovery, AfterSigkillTheRunningWorkersAreReadoptedAndFinishToTheSameResult) {
  Daemon daemon({"--concurrency", "2", "--checkpoint-interval", "0.2"});
  auto stub = daemon.stub();
  const v1::Scenario long_one = long_scenario(3);
  const v1::Job first = submit(*stub, long_one);
  const v1::Job second = submit(*stub, long_one);
  const v1::Job queued = submit(*stub, small_scenario());
  wait_for_step(*stub, first.job_id(), 5);
  wait_for_step(*stub, second.job_id(), 5);
  const auto before = get_job(*stub, first.job_id());
  ASSERT_TRUE(before && before->has_worker());

  EXPECT_EQ(daemon.stop(SIGKILL), 128 + SIGKILL);
  EXPECT_EQ(orphaned_workers().size(), 2u) << "the workers died with their daemon";
  daemon.start();
  stub = daemon.stub();
  EXPECT_NE(daemon.log_text().find("re-adopted its worker (pid " +
                                   std::to_string(before->worker().pid()) + ", running)"),
            std::string::npos)
      << daemon.log_text();

  for (const v1::Job& job : {first, second}) {
    const v1::Job done = wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
    EXPECT_EQ(done.attempt(), 1);
    EXPECT_EQ(done.worker_crashes(), 0u);
    EXPECT_FALSE(done.has_worker());
    expect_one_unbroken_attempt(*stub, job.job_id());
  }
  wait_for_state(*stub, queued.job_id(), v1::Job::SUCCEEDED);
  const fs::path reference = uninterrupted_result(daemon, long_one);
  for (const v1::Job& job : {first, second}) {
    EXPECT_EQ(
        shell(kSame + " " + result_of(daemon, job.job_id()).string() + " " + reference.string()),
        0);
  }
  expect_no_leftovers(daemon);
}

TEST(CrashRecovery, SigtermLeavesTheWorkerRunningAndTheNextDaemonReadoptsIt) {
  Daemon daemon({"--checkpoint-interval", "0.2"});
  auto stub = daemon.stub();
  const v1::Scenario scenario = long_scenario(20);
  const v1::Job job = submit(*stub, scenario);
  wait_for_step(*stub, job.job_id(), 5);
  EXPECT_EQ(daemon.stop(SIGTERM), 0);
  EXPECT_NE(daemon.log_text().find("stopped cleanly"), std::string::npos) << daemon.log_text();
  EXPECT_NE(daemon.log_text().find("left running in worker pid"), std::string::npos);
  ASSERT_EQ(orphaned_workers().size(), 1u) << daemon.log_text();

  daemon.start();
  stub = daemon.stub();
  const v1::Job done = wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
  EXPECT_EQ(done.attempt(), 1);
  expect_one_unbroken_attempt(*stub, job.job_id());
  EXPECT_EQ(shell(kSame + " " + result_of(daemon, job.job_id()).string() + " " +
                  uninterrupted_result(daemon, scenario).string()),
            0);
  expect_no_leftovers(daemon);
}

TEST(CrashRecovery, AWorkerThatFinishedWhileNoDaemonRanHasItsResultTakenAtRestart) {
  Daemon daemon;
  auto stub = daemon.stub();
  const v1::Scenario scenario = long_scenario(1);
  const v1::Job job = submit(*stub, scenario);
  wait_for_step(*stub, job.job_id(), 2);
  daemon.stop(SIGKILL);
  const auto workers = orphaned_workers();
  ASSERT_EQ(workers.size(), 1u);
  int status = 0;
  ASSERT_EQ(waitpid(workers[0], &status, 0), workers[0]);  // it runs to its end
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);

  daemon.start();
  stub = daemon.stub();
  const v1::Job done = wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED, 30s);
  EXPECT_EQ(done.attempt(), 1);
  EXPECT_GT(done.result().size_bytes(), 0u);
  EXPECT_EQ(done.result().size_bytes(), fs::file_size(result_of(daemon, job.job_id())));
  expect_one_unbroken_attempt(*stub, job.job_id());
  EXPECT_EQ(shell(kSame + " " + result_of(daemon, job.job_id()).string() + " " +
                  uninterrupted_result(daemon, scenario).string()),
            0);
}

TEST(CrashRecovery, AWorkerKilledWhileNoDaemonRanIsACrashAndResumesFromItsCheckpoint) {
  Daemon daemon({"--checkpoint-interval", "0.2", "--worker-crash-backoff", "0.2"});
  auto stub = daemon.stub();
  const v1::Scenario scenario = long_scenario(3);
  const v1::Job job = submit(*stub, scenario);
  const std::uint64_t checkpoint = wait_for_checkpoint(*stub, job.job_id());
  ASSERT_GT(checkpoint, 0u);
  daemon.stop(SIGKILL);
  const auto workers = orphaned_workers();
  ASSERT_EQ(workers.size(), 1u);
  ASSERT_EQ(kill(workers[0], SIGKILL), 0);
  waitpid(workers[0], nullptr, 0);

  daemon.start();
  stub = daemon.stub();
  expect_resumed_after_one_crash(daemon, *stub, job.job_id(), scenario, "exit status is unknown");
  expect_no_leftovers(daemon);
}

TEST(CrashRecovery, WithStopWorkersOnShutdownSigtermRequeuesTheJobToResumeAfterTheRestart) {
  Daemon daemon({"--checkpoint-interval", "0.2", "--stop-workers-on-shutdown"});
  auto stub = daemon.stub();
  const v1::Scenario scenario = long_scenario(3);
  const v1::Job job = submit(*stub, scenario);
  wait_for_checkpoint(*stub, job.job_id());
  EXPECT_EQ(daemon.stop(SIGTERM), 0);
  EXPECT_NE(daemon.log_text().find("stopped cleanly"), std::string::npos) << daemon.log_text();
  EXPECT_TRUE(orphaned_workers().empty());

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

TEST(CrashRecovery, AJobStoppedMoreThanMaxAttemptsTimesWithoutACheckpointFailsWithTheReason) {
  // No checkpoints: a stopped worker writes a last one otherwise.
  Daemon daemon(
      {"--max-attempts", "1", "--stop-workers-on-shutdown", "--checkpoint-interval", "-1"});
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, long_scenario(20));
  wait_for_step(*stub, job.job_id(), 5);
  daemon.stop(SIGTERM);
  daemon.start();
  stub = daemon.stub();
  const v1::Job failed = wait_for_state(*stub, job.job_id(), v1::Job::FAILED, 10s);
  EXPECT_EQ(failed.failure().reason(), "TOO_MANY_ATTEMPTS");
  EXPECT_NE(failed.failure().message().find("max_attempts is 1"), std::string::npos)
      << failed.failure().message();
}

// A daemon that re-adopted a worker and then cannot listen (its port is
// taken) exits with its error, not an abort, and leaves the worker running
// for the next one.
TEST(CrashRecovery, ADaemonThatCannotListenAfterAdoptingExitsCleanlyAndLeavesTheWorker) {
  Daemon daemon;
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, long_scenario(20));
  wait_for_step(*stub, job.job_id(), 5);
  daemon.stop(SIGKILL);
  ASSERT_EQ(orphaned_workers().size(), 1u);

  const int busy = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(busy, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(busy, 1), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(getsockname(busy, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const int code = shell(std::string(LDEMD_PATH) + " --data-dir " + daemon.data_dir().string() +
                         " --listen 127.0.0.1:" + std::to_string(ntohs(address.sin_port)) +
                         " --worker-threads 1 >> " + daemon.log_path().string() + " 2>&1");
  close(busy);
  EXPECT_EQ(code, 1) << daemon.log_text();
  EXPECT_NE(daemon.log_text().find("cannot listen"), std::string::npos) << daemon.log_text();
  EXPECT_EQ(orphaned_workers().size(), 1u) << "the worker did not survive the failed start";

  daemon.start();
  stub = daemon.stub();
  const v1::Job done = wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
  EXPECT_EQ(done.attempt(), 1);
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
  EXPECT_EQ(found->state(), v1::Job::QUEUED) << daemon.log_text();
}

}  // namespace
}  // namespace ldem::testing
