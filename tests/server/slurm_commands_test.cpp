// SPDX-License-Identifier: Apache-2.0
// The Slurm executor's pure parts: the sbatch argument vector, and what
// sbatch, squeue, scontrol and sacct print (as slurm-wlm 22.05 prints it).
#include "slurm_commands.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>

namespace ldem::server {
namespace {

SbatchRequest request() {
  SbatchRequest r;
  r.job_id = "0123abcd";
  r.batch_script = "/shared/ldem-worker.sbatch";
  r.worker_argv = {"/opt/ldem/bin/ldemd", "worker",        "--start-file",
                   "/shared/c/j.start",   "--events-file", "/shared/c/j.events"};
  r.output = "/shared/c/j.worker.log";
  r.working_directory = "/shared/c";
  return r;
}

TEST(SbatchArguments, HoldTheJobNeverRequeueItAndEndWithTheScriptAndTheWorkerCommand) {
  const auto argv = sbatch_arguments(request());
  const std::vector<std::string> expected = {"sbatch",
                                             "--parsable",
                                             "--hold",
                                             "--no-requeue",
                                             "--job-name=ldem-0123abcd",
                                             "--output=/shared/c/j.worker.log",
                                             "--chdir=/shared/c",
                                             "/shared/ldem-worker.sbatch",
                                             "/opt/ldem/bin/ldemd",
                                             "worker",
                                             "--start-file",
                                             "/shared/c/j.start",
                                             "--events-file",
                                             "/shared/c/j.events"};
  EXPECT_EQ(argv, expected);
}

TEST(SbatchArguments, PartitionAccountThreadsMemoryAndExtraArgsComeBeforeTheScript) {
  SbatchRequest r = request();
  r.partition = "compute";
  r.account = "geo";
  r.cpus_per_task = 8;
  r.memory_bytes = (3ull << 30) + 1;  // rounded up to whole MiB
  r.extra_args = {"--qos=normal", "--time=01:00:00"};
  const auto argv = sbatch_arguments(r);
  const auto script = std::find(argv.begin(), argv.end(), "/shared/ldem-worker.sbatch");
  ASSERT_NE(script, argv.end());
  for (const std::string expected : {"--partition=compute", "--account=geo", "--cpus-per-task=8",
                                     "--mem=3073M", "--qos=normal", "--time=01:00:00"}) {
    const auto at = std::find(argv.begin(), argv.end(), expected);
    EXPECT_LT(at, script) << expected;
  }
}

TEST(SbatchArguments, AStrangePathStaysOneArgument) {
  SbatchRequest r = request();
  r.output = "/shared/my dir/$(rm -rf)/j.log";
  const auto argv = sbatch_arguments(r);
  EXPECT_NE(std::find(argv.begin(), argv.end(), "--output=/shared/my dir/$(rm -rf)/j.log"),
            argv.end());
}

TEST(ParseSbatchJobId, ReadsTheIdWithOrWithoutACluster) {
  EXPECT_EQ(parse_sbatch_job_id("123\n").value(), 123u);
  EXPECT_EQ(parse_sbatch_job_id("4567;cluster-a\n").value(), 4567u);
}

TEST(ParseSbatchJobId, AnythingElseIsAnErrorThatShowsWhatWasPrinted) {
  for (const char* out : {"", "\n", "Submitted batch job 12\n", "0\n", "12x"}) {
    const auto id = parse_sbatch_job_id(out);
    ASSERT_FALSE(id.ok()) << out;
    EXPECT_EQ(id.status().reason(), "WORKER_START_FAILED");
    EXPECT_NE(id.status().message().find("printed no job id"), std::string::npos);
  }
}

TEST(ParseSqueueStates, ReadsOneJobPerLineAndSkipsWhatIsNotAJob) {
  const auto states = parse_squeue_states("12 RUNNING\n13 PENDING\nbogus LINE\n14 COMPLETED\n");
  ASSERT_EQ(states.size(), 3u);
  EXPECT_EQ(states.at(12), "RUNNING");
  EXPECT_EQ(states.at(13), "PENDING");
  EXPECT_EQ(states.at(14), "COMPLETED");
  EXPECT_TRUE(parse_squeue_states("").empty());
}

TEST(SlurmStateIsActive, OnlyStatesOfAJobThatHasNotEnded) {
  for (const char* active : {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED",
                             "REQUEUED", "REQUEUE_HOLD", "SIGNALING", "STAGE_OUT"}) {
    EXPECT_TRUE(slurm_state_is_active(active)) << active;
  }
  for (const char* ended : {"COMPLETED", "CANCELLED", "FAILED", "TIMEOUT", "NODE_FAIL", "PREEMPTED",
                            "BOOT_FAIL", "DEADLINE", "OUT_OF_MEMORY", ""}) {
    EXPECT_FALSE(slurm_state_is_active(ended)) << ended;
  }
}

// As `scontrol show job -o 1` printed it on the loopback cluster (shortened).
constexpr const char* kScontrolFailed =
    "JobId=1 JobName=ldem-ab UserId=root(0) GroupId=root(0) MCS_label=N/A Priority=4294901759 "
    "Nice=0 Account=(null) QOS=(null) JobState=FAILED Reason=NonZeroExitCode Dependency=(null) "
    "Requeue=0 Restarts=0 BatchFlag=1 Reboot=0 ExitCode=1:0 RunTime=00:00:01 "
    "Command=/tmp/ldem worker.sbatch /usr/bin/ldemd worker ExitCode=7:7 JobState=COMPLETED "
    "WorkDir=/tmp\n";

TEST(ParseScontrolJob, ReadsStateReasonAndExitCodeBeforeTheCommand) {
  const auto end = parse_scontrol_job(kScontrolFailed);
  ASSERT_TRUE(end);
  EXPECT_EQ(end->state, "FAILED");
  EXPECT_EQ(end->reason, "NonZeroExitCode");
  EXPECT_EQ(end->exit_code, 1);
  EXPECT_EQ(end->signal, 0);
  EXPECT_FALSE(parse_scontrol_job("slurm_load_jobs error: Invalid job id specified\n"));
}

TEST(ParseSacctJob, ReadsTheAllocationLine) {
  const auto end = parse_sacct_job("CANCELLED by 0|0:15|None\n");
  ASSERT_TRUE(end);
  EXPECT_EQ(end->state, "CANCELLED");
  EXPECT_EQ(end->exit_code, 0);
  EXPECT_EQ(end->signal, 15);
  EXPECT_EQ(parse_sacct_job("NODE_FAIL|0:0|None\n")->state, "NODE_FAIL");
  EXPECT_FALSE(parse_sacct_job(""));
}

TEST(SlurmWorkerExit, ACrashNamesTheSlurmJobItsStateAndExitCode) {
  const WorkerExit exit = slurm_worker_exit(12, parse_scontrol_job(kScontrolFailed));
  EXPECT_EQ(exit.describe(),
            "ended as Slurm job 12 in state FAILED (exit code 1), reason NonZeroExitCode");
  EXPECT_EQ(exit.exit_code, 1);
  EXPECT_TRUE(exit.interrupted_by.empty());
  EXPECT_TRUE(exit.cancelled_outside.empty());
}

TEST(SlurmWorkerExit, AKillBySignalKeepsTheSignal) {
  const WorkerExit exit = slurm_worker_exit(5, SlurmJobEnd{"FAILED", "None", 0, SIGKILL});
  EXPECT_EQ(exit.signal, SIGKILL);
  EXPECT_EQ(exit.describe(), "ended as Slurm job 5 in state FAILED (exit code 0, signal 9)");
}

TEST(SlurmWorkerExit, ANodeFailureOrPreemptionIsAnInterruptionNotACrash) {
  for (const char* state : {"NODE_FAIL", "PREEMPTED", "BOOT_FAIL"}) {
    const WorkerExit exit = slurm_worker_exit(7, SlurmJobEnd{state, "None", 0, 0});
    EXPECT_EQ(exit.interrupted_by,
              std::string("Slurm job 7 ended ") + state + " (its node failed or it was preempted)");
    EXPECT_TRUE(exit.cancelled_outside.empty());
  }
}

TEST(SlurmWorkerExit, ASlurmCancelIsACancelFromOutside) {
  const WorkerExit exit = slurm_worker_exit(9, SlurmJobEnd{"CANCELLED", "None", 0, 15});
  EXPECT_EQ(exit.cancelled_outside, "cancelled in Slurm (scancel of Slurm job 9)");
  EXPECT_TRUE(exit.interrupted_by.empty());
}

TEST(SlurmWorkerExit, AJobSlurmForgotHasNoKnownStatus) {
  const WorkerExit exit = slurm_worker_exit(3, std::nullopt);
  EXPECT_FALSE(exit.status_known);
  EXPECT_EQ(exit.describe(),
            "ended as Slurm job 3, which Slurm no longer knows (no state or exit code)");
}

}  // namespace
}  // namespace ldem::server
