// SPDX-License-Identifier: Apache-2.0
// A worker that dies (SIGKILL), runs out of its memory limit, or cannot
// write its result fails only its own job, with the reason; the daemon and
// the other jobs carry on.
#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

TEST(WorkerFailure, AWorkerKilledWithSigkillFailsOnlyItsJobWithTheReason) {
  Daemon daemon({"--concurrency", "2", "--max-worker-crashes", "1"});
  auto stub = daemon.stub();
  const v1::Job victim = submit(*stub, long_scenario(20));
  wait_for_step(*stub, victim.job_id(), 5);
  const auto workers = workers_of(daemon.pid());
  ASSERT_EQ(workers.size(), 1u);
  const fs::path partial = daemon.data_dir() / "results" / (victim.job_id() + ".h5.partial");
  const v1::Job other = submit(*stub, long_scenario(1));
  wait_for_state(*stub, other.job_id(), v1::Job::RUNNING);
  const bool was_writing = fs::exists(partial);  // the result is open while the job runs
  ASSERT_EQ(kill(workers[0], SIGKILL), 0);

  const v1::Job failed = wait_for_state(*stub, victim.job_id(), v1::Job::FAILED, 10s);
  EXPECT_TRUE(was_writing) << partial << " was not there while the job ran";
  EXPECT_FALSE(fs::exists(partial)) << "the dead worker's half-written result is left behind";
  EXPECT_EQ(failed.failure().reason(), "WORKER_CRASHED");
  EXPECT_NE(failed.failure().message().find("killed by signal 9"), std::string::npos)
      << failed.failure().message();
  EXPECT_NE(failed.failure().message().find("crash 1 of max_worker_crashes 1"), std::string::npos)
      << failed.failure().message();
  const Watched w = watch(*stub, victim.job_id());
  ASSERT_TRUE(w.status.ok()) << w.status.error_code() << " " << w.status.error_message();
  ASSERT_FALSE(w.events.empty());
  ASSERT_TRUE(w.events.back().has_outcome());
  EXPECT_EQ(w.events.back().outcome().failure().reason(), "WORKER_CRASHED");
  // The other job and new ones carry on.
  wait_for_state(*stub, other.job_id(), v1::Job::SUCCEEDED);
  const v1::Job after = submit(*stub, small_scenario());
  wait_for_state(*stub, after.job_id(), v1::Job::SUCCEEDED);
  EXPECT_FALSE(fs::exists(daemon.data_dir() / "results" / (victim.job_id() + ".h5")));
}

// By default a crashed worker is retried: the job goes back to the queue,
// waits its backoff, resumes from its checkpoint and ends with the result an
// uninterrupted run gives, bit for bit.
TEST(WorkerFailure, AKilledWorkerIsRetriedFromItsCheckpointToTheSameResult) {
  Daemon daemon({"--checkpoint-interval", "0.2", "--worker-crash-backoff", "0.2"});
  auto stub = daemon.stub();
  const v1::Scenario scenario = long_scenario(3);
  const v1::Job job = submit(*stub, scenario);
  const std::uint64_t checkpoint = wait_for_checkpoint(*stub, job.job_id());
  ASSERT_GT(checkpoint, 0u);
  const auto workers = workers_of(daemon.pid());
  ASSERT_EQ(workers.size(), 1u);
  ASSERT_EQ(kill(workers[0], SIGKILL), 0);
  expect_resumed_after_one_crash(daemon, *stub, job.job_id(), scenario, "killed by signal 9");
}

TEST(WorkerFailure, AScenarioThatExhaustsTheWorkersMemoryLimitFailsWithOutOfMemory) {
  if (kUnderSanitizer) GTEST_SKIP() << "a sanitizer's shadow memory does not fit an RLIMIT_AS";
  // The worker's own address space (libraries, thread stacks) first, measured
  // on a running worker of a tiny model; the limit then leaves 16 MiB more,
  // and the big model needs about 70 MiB (glibc gives back its spare arena
  // reservations under a limit, so the margin must be wide).
  std::uint64_t baseline = 0;
  {
    Daemon probe;
    auto stub = probe.stub();
    const v1::Job job = submit(*stub, long_scenario(3));
    wait_for_step(*stub, job.job_id(), 5);
    for (pid_t w : workers_of(probe.pid())) {
      std::ifstream status("/proc/" + std::to_string(w) + "/status");
      std::string key;
      std::uint64_t kib = 0;
      while (status >> key) {
        if (key == "VmSize:" && status >> kib) baseline = kib * 1024;
      }
    }
  }
  ASSERT_GT(baseline, 0u);
  const std::uint64_t limit = baseline + (16u << 20);
  Daemon daemon({"--worker-memory-limit", std::to_string(limit)});
  auto stub = daemon.stub();
  v1::Scenario big = small_scenario();
  big.mutable_domain()->set_cells_x(56);
  big.mutable_domain()->set_cells_y(56);
  big.mutable_domain()->set_cells_z(56);
  big.mutable_outputs()->clear_lines();
  big.mutable_outputs()->clear_probes();
  const v1::Job job = submit(*stub, big);
  EXPECT_GT(job.memory_estimate_bytes(), 64u << 20);
  const v1::Job failed = wait_for_state(*stub, job.job_id(), v1::Job::FAILED, 60s);
  EXPECT_TRUE(failed.failure().reason() == "OUT_OF_MEMORY" ||
              failed.failure().reason() == "WORKER_CRASHED")
      << failed.failure().reason();
  EXPECT_NE(failed.failure().message().find("memory"), std::string::npos)
      << failed.failure().message();
  const v1::Job small = submit(*stub, small_scenario());
  wait_for_state(*stub, small.job_id(), v1::Job::SUCCEEDED);
}

TEST(WorkerFailure, AResultThatCannotBeWrittenFailsTheJobWithAnIoErrorAndTheDaemonStaysHealthy) {
  Daemon daemon;
  auto stub = daemon.stub();
  // The results directory replaced by a plain file: the worker cannot create
  // its result (as with a full or failing disk).
  const fs::path results = daemon.data_dir() / "results";
  fs::remove_all(results);
  std::ofstream(results) << "not a directory";
  const v1::Job job = submit(*stub, small_scenario());
  const v1::Job failed = wait_for_state(*stub, job.job_id(), v1::Job::FAILED);
  EXPECT_EQ(failed.failure().reason(), "IO_ERROR");
  EXPECT_NE(failed.failure().message().find("results"), std::string::npos)
      << failed.failure().message();
  // One readable line: no HDF5 stack dump, no buffer addresses.
  EXPECT_EQ(failed.failure().message().find('\n'), std::string::npos) << failed.failure().message();
  EXPECT_EQ(failed.failure().message().find("0x"), std::string::npos) << failed.failure().message();
  fs::remove(results);
  fs::create_directory(results);
  const v1::Job next = submit(*stub, small_scenario());
  wait_for_state(*stub, next.job_id(), v1::Job::SUCCEEDED);
}

}  // namespace
}  // namespace ldem::testing
