// SPDX-License-Identifier: Apache-2.0
// The job lifecycle's transitions, table-driven: each row is a job in some
// state, one input, and the state, events and actions that must follow. No
// daemon, database or process: the whole table runs in milliseconds.
#include "job_state.hpp"

#include <gtest/gtest.h>
#include <signal.h>

#include <functional>

namespace ldem::server::job_state {
namespace {

Timestamp at(std::int64_t seconds) {
  Timestamp t;
  t.set_seconds(seconds);
  return t;
}

v1::Job job_in(v1::Job::State state, int attempt = 0, bool cancel_requested = false) {
  v1::Job job;
  job.set_job_id("j");
  job.set_state(state);
  job.set_attempt(attempt);
  job.set_cancel_requested(cancel_requested);
  job.set_checkpoint_step(40);
  return job;
}

// A running job whose current attempt started from its latest checkpoint
// (it wrote none since), stopped `stalls` times in a row already that way,
// and whose worker crashed `crashes` times.
v1::Job stalled(int attempt, std::uint32_t stalls, std::uint32_t crashes = 0) {
  v1::Job job = job_in(v1::Job::RUNNING, attempt);
  job.set_attempt_start_step(job.checkpoint_step());
  job.set_interruptions_without_progress(stalls);
  job.set_worker_crashes(crashes);
  return job;
}

v1::WorkerOutcome outcome(v1::Job::State state, const std::string& reason = "") {
  v1::WorkerOutcome o;
  o.set_state(state);
  if (!reason.empty()) o.mutable_failure()->set_reason(reason);
  return o;
}

WorkerEnd ended(std::optional<v1::WorkerOutcome> o, bool readable_result = true,
                bool stopping = false) {
  WorkerEnd end;
  end.outcome = std::move(o);
  if (end.outcome && end.outcome->state() == v1::Job::SUCCEEDED) {
    if (readable_result) {
      end.result.emplace().set_size_bytes(1234);
    } else {
      end.result_failure.set_reason("IO_ERROR");
      end.result_failure.set_message("cannot be read");
    }
  }
  end.exit.exit_code = end.outcome ? 0 : -1;
  end.exit.signal = end.outcome ? 0 : SIGKILL;
  end.daemon_stopping = stopping;
  return end;
}

// One event as a short word, so that a row can spell the expected log.
std::string word(const v1::JobEvent& e) {
  if (e.has_outcome()) return "outcome:" + v1::Job::State_Name(e.outcome().state());
  if (e.has_state_change()) return v1::Job::State_Name(e.state_change().state());
  if (e.has_warning()) return "warning";
  return "other";
}

struct Row {
  std::string name;
  v1::Job job;
  std::function<Result<Transition>(const v1::Job&)> input;
  // Expected: an error reason, or the state, the events and the actions.
  std::string error_reason;
  v1::Job::State state = v1::Job::STATE_UNSPECIFIED;
  std::vector<std::string> events;
  Actions actions;
  int attempt = -1;            // -1: unchanged
  std::string failure_reason;  // for FAILED
};

using Input = std::function<Result<Transition>(const v1::Job&)>;

Row refused(std::string name, v1::Job job, Input input, std::string reason) {
  Row r;
  r.name = std::move(name);
  r.job = std::move(job);
  r.input = std::move(input);
  r.error_reason = std::move(reason);
  return r;
}

Row becomes(std::string name, v1::Job job, Input input, v1::Job::State state,
            std::vector<std::string> events, Actions actions, int attempt = -1,
            std::string failure_reason = "") {
  Row r;
  r.name = std::move(name);
  r.job = std::move(job);
  r.input = std::move(input);
  r.state = state;
  r.events = std::move(events);
  r.actions = actions;
  r.attempt = attempt;
  r.failure_reason = std::move(failure_reason);
  return r;
}

Actions spawn() {
  Actions a;
  a.spawn_worker = true;
  return a;
}
Actions signal() {
  Actions a;
  a.signal_worker = true;
  return a;
}
Actions ended_actions() {
  Actions a;
  a.remove_checkpoint = true;
  return a;
}

std::vector<Row> rows() {
  const Timestamp now = at(100);
  auto start_with = [now](bool resume) {
    return [now, resume](const v1::Job& j) { return start(j, resume, now); };
  };
  auto cancel_now = [now](const v1::Job& j) { return cancel(j, now); };
  auto worker = [now](WorkerEnd end) {
    return [now, end](const v1::Job& j) -> Result<Transition> { return worker_ended(j, end, now); };
  };
  auto recover_with = [now](int max_attempts) {
    return [now, max_attempts](const v1::Job& j) -> Result<Transition> {
      return recover(j, max_attempts, now);
    };
  };
  using S = v1::Job;
  return {
      becomes("start a queued job", job_in(S::QUEUED, 0), start_with(false), S::RUNNING,
              {"RUNNING"}, spawn(), 1),
      becomes("start again after a restart", job_in(S::QUEUED, 1), start_with(true), S::RUNNING,
              {"RUNNING"}, spawn(), 2),
      refused("start a running job", job_in(S::RUNNING, 1), start_with(false), "NOT_QUEUED"),
      refused("start a cancelled job", job_in(S::CANCELLED, 0), start_with(false), "NOT_QUEUED"),
      becomes("cancel a queued job", job_in(S::QUEUED), cancel_now, S::CANCELLED,
              {"CANCELLED", "outcome:CANCELLED"}, ended_actions()),
      becomes("cancel a running job", job_in(S::RUNNING, 1), cancel_now, S::RUNNING, {}, signal()),
      refused("cancel a finished job", job_in(S::SUCCEEDED, 1), cancel_now, "JOB_ALREADY_ENDED"),
      refused("cancel a failed job", job_in(S::FAILED, 1), cancel_now, "JOB_ALREADY_ENDED"),
      becomes("worker succeeds", job_in(S::RUNNING, 1), worker(ended(outcome(S::SUCCEEDED))),
              S::SUCCEEDED, {"SUCCEEDED", "outcome:SUCCEEDED"}, ended_actions()),
      becomes("worker succeeds but its result is unreadable", job_in(S::RUNNING, 1),
              worker(ended(outcome(S::SUCCEEDED), false)), S::FAILED, {"FAILED", "outcome:FAILED"},
              ended_actions(), -1, "IO_ERROR"),
      becomes("worker reports failure", job_in(S::RUNNING, 1),
              worker(ended(outcome(S::FAILED, "NUMERICAL_INSTABILITY"))), S::FAILED,
              {"FAILED", "outcome:FAILED"}, ended_actions(), -1, "NUMERICAL_INSTABILITY"),
      becomes("worker stops after a cancel", job_in(S::RUNNING, 1, true),
              worker(ended(outcome(S::CANCELLED))), S::CANCELLED,
              {"CANCELLED", "outcome:CANCELLED"}, ended_actions()),
      becomes("worker killed after a cancel", job_in(S::RUNNING, 1, true),
              worker(ended(std::nullopt)), S::CANCELLED, {"CANCELLED", "outcome:CANCELLED"},
              ended_actions()),
      becomes("worker crashes: re-queued", job_in(S::RUNNING, 1), worker(ended(std::nullopt)),
              S::QUEUED, {"QUEUED"}, {}, 1),
      becomes("worker crashes the max_worker_crashes-th time", stalled(3, 0, 2),
              worker(ended(std::nullopt)), S::FAILED, {"FAILED", "outcome:FAILED"}, ended_actions(),
              -1, "WORKER_CRASHED"),
      becomes("daemon stops while it runs", job_in(S::RUNNING, 1),
              worker(ended(std::nullopt, true, /*stopping=*/true)), S::QUEUED, {"QUEUED"}, {}, 1),
      becomes("daemon stops a third time with no new checkpoint", stalled(3, 2),
              worker(ended(std::nullopt, true, /*stopping=*/true)), S::FAILED,
              {"FAILED", "outcome:FAILED"}, ended_actions(), 3, "TOO_MANY_ATTEMPTS"),
      becomes("daemon stops while a cancelled job winds down", job_in(S::RUNNING, 1, true),
              worker(ended(outcome(S::CANCELLED), true, /*stopping=*/true)), S::CANCELLED,
              {"CANCELLED", "outcome:CANCELLED"}, ended_actions()),
      becomes("worker ends for a job settled meanwhile", job_in(S::CANCELLED, 1),
              worker(ended(outcome(S::SUCCEEDED))), S::CANCELLED, {}, {}),
      becomes("recovered after a restart", job_in(S::RUNNING, 1), recover_with(3), S::QUEUED,
              {"QUEUED"}, {}, 1),
      becomes("recovered once too often without a new checkpoint", stalled(3, 2), recover_with(3),
              S::FAILED, {"FAILED", "outcome:FAILED"}, ended_actions(), 3, "TOO_MANY_ATTEMPTS"),
      becomes("recovered after any number of restarts that each checkpointed",
              job_in(S::RUNNING, 50), recover_with(3), S::QUEUED, {"QUEUED"}, {}, 50),
  };
}

TEST(JobState, EveryTransitionOfTheTable) {
  for (const Row& row : rows()) {
    SCOPED_TRACE(row.name);
    const auto t = row.input(row.job);
    if (!row.error_reason.empty()) {
      ASSERT_FALSE(t.ok());
      EXPECT_EQ(t.status().reason(), row.error_reason);
      continue;
    }
    ASSERT_TRUE(t.ok()) << t.status().to_string();
    EXPECT_EQ(t->job.state(), row.state);
    std::vector<std::string> words;
    for (const auto& e : t->events) words.push_back(word(e));
    EXPECT_EQ(words, row.events);
    EXPECT_EQ(t->actions.spawn_worker, row.actions.spawn_worker);
    EXPECT_EQ(t->actions.signal_worker, row.actions.signal_worker);
    EXPECT_EQ(t->actions.remove_checkpoint, row.actions.remove_checkpoint);
    EXPECT_EQ(t->job.attempt(), row.attempt >= 0 ? row.attempt : row.job.attempt());
    if (!row.failure_reason.empty()) {
      EXPECT_EQ(t->job.failure().reason(), row.failure_reason);
      EXPECT_EQ(t->events.back().outcome().failure().reason(), row.failure_reason);
    }
    // Events carry the attempt they belong to; a terminal job has its end time.
    for (const auto& e : t->events) EXPECT_EQ(e.attempt(), t->job.attempt());
    if (is_terminal(t->job.state()) && !is_terminal(row.job.state())) {
      EXPECT_EQ(t->job.end_time().seconds(), 100);
    }
  }
}

TEST(JobState, AStartSaysWhetherItResumesAndFromWhichStep) {
  const auto fresh = start(job_in(v1::Job::QUEUED), false, at(5));
  ASSERT_TRUE(fresh.ok());
  EXPECT_EQ(fresh->events[0].state_change().message(), "attempt 1");
  EXPECT_EQ(fresh->job.start_time().seconds(), 5);
  const auto resumed = start(job_in(v1::Job::QUEUED, 1), true, at(5));
  ASSERT_TRUE(resumed.ok());
  EXPECT_EQ(resumed->events[0].state_change().message(),
            "attempt 2, resuming from the checkpoint at step 40");
}

TEST(JobState, ASucceededOutcomeCarriesTheResultAndACrashSaysHowTheWorkerDied) {
  const Transition done =
      worker_ended(job_in(v1::Job::RUNNING, 1), ended(outcome(v1::Job::SUCCEEDED)), at(9));
  EXPECT_EQ(done.job.result().size_bytes(), 1234u);
  EXPECT_EQ(done.events.back().outcome().result().size_bytes(), 1234u);

  WorkerEnd crash = ended(std::nullopt);
  crash.policy.max_worker_crashes = 1;  // no retry: the crash fails the job
  crash.memory_limit_bytes = 1 << 20;
  crash.exit.stderr_tail = "std::bad_alloc";
  const Transition crashed = worker_ended(job_in(v1::Job::RUNNING, 1), crash, at(9));
  const std::string& message = crashed.job.failure().message();
  EXPECT_NE(message.find("killed by signal 9"), std::string::npos) << message;
  EXPECT_NE(message.find("out-of-memory killer"), std::string::npos) << message;
  EXPECT_NE(message.find("std::bad_alloc"), std::string::npos) << message;
  EXPECT_NE(message.find("1048576 bytes"), std::string::npos) << message;
}

// Crashes of the job's own worker are retried with a doubling backoff up to
// max_worker_crashes; restarts of the daemon count only when the job wrote
// no checkpoint meanwhile, and a new checkpoint resets that count.
TEST(JobState, CrashesBackOffAndOnlyStallsOfTheDaemonCountAgainstTheJob) {
  WorkerEnd crash = ended(std::nullopt);
  crash.policy = {3, 4, 2.5};
  v1::Job job = job_in(v1::Job::RUNNING, 1);
  std::vector<double> backoffs;
  for (int i = 0; i < 4; ++i) {
    const Transition t = worker_ended(job, crash, at(9));
    backoffs.push_back(t.actions.backoff_seconds);
    EXPECT_EQ(t.job.worker_crashes(), std::uint32_t(i + 1));
    if (i < 3) {
      ASSERT_EQ(t.job.state(), v1::Job::QUEUED);
      const std::string& message = t.events.back().state_change().message();
      EXPECT_NE(message.find("worker crash " + std::to_string(i + 1) + " of 4"), std::string::npos)
          << message;
      EXPECT_NE(message.find("resumes from the checkpoint at step 40"), std::string::npos)
          << message;
    } else {
      EXPECT_EQ(t.job.state(), v1::Job::FAILED);
      EXPECT_NE(t.job.failure().message().find("crash 4 of max_worker_crashes 4"),
                std::string::npos)
          << t.job.failure().message();
    }
    job = t.job;
    job.set_state(v1::Job::RUNNING);
  }
  EXPECT_EQ(backoffs, (std::vector<double>{2.5, 5, 10, 0}));

  // Two stalled restarts, then one after a new checkpoint: the count restarts.
  v1::Job restarted = stalled(2, 2);
  restarted.set_checkpoint_step(80);  // past the step the attempt started from
  const Transition t = recover(restarted, 3, at(9));
  EXPECT_EQ(t.job.state(), v1::Job::QUEUED);
  EXPECT_EQ(t.job.interruptions_without_progress(), 0u);
  const auto next = start(t.job, true, at(10));
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(next->job.attempt_start_step(), 80u);
}

// A worker that a reboot took is an interruption, not a crash of its own;
// any ending of a RUNNING job forgets its worker record.
TEST(JobState, AWorkerLostToARebootIsAnInterruptionAndAnEndingClearsTheWorkerRecord) {
  v1::Job job = job_in(v1::Job::RUNNING, 1);
  job.mutable_worker()->set_pid(4242);
  WorkerEnd lost = ended(std::nullopt);
  lost.exit.status_known = false;
  lost.interruption = "the machine restarted during attempt 1";
  const Transition t = worker_ended(job, lost, at(9));
  EXPECT_EQ(t.job.state(), v1::Job::QUEUED);
  EXPECT_EQ(t.job.worker_crashes(), 0u);
  EXPECT_EQ(t.actions.backoff_seconds, 0);
  EXPECT_NE(t.events.back().state_change().message().find("the machine restarted during attempt 1"),
            std::string::npos)
      << t.events.back().state_change().message();
  EXPECT_FALSE(t.job.has_worker());
  // Its outcome, when it wrote one before the reboot, counts.
  lost.outcome = outcome(v1::Job::FAILED);
  EXPECT_EQ(worker_ended(job, lost, at(9)).job.state(), v1::Job::FAILED);
  // Without a reboot, an unknown ending is a crash and says so.
  lost = ended(std::nullopt);
  lost.exit.status_known = false;
  const Transition crashed = worker_ended(job, lost, at(9));
  EXPECT_EQ(crashed.job.worker_crashes(), 1u);
  EXPECT_NE(crashed.events.back().state_change().message().find("exit status is unknown"),
            std::string::npos);
  EXPECT_FALSE(crashed.job.has_worker());
  EXPECT_FALSE(recover(job, 3, at(9)).job.has_worker());
}

// An operator's scancel is not a crash to retry: the job ends CANCELLED with
// the executor's reason, whether or not the worker reported its cancel; a
// cancel ldem asked for keeps its own message.
TEST(JobState, AWorkerCancelledOutsideLdemEndsTheJobCancelledWithTheReason) {
  const std::string reason = "cancelled in Slurm (scancel of Slurm job 9)";
  for (const bool reported : {false, true}) {
    WorkerEnd cancelled =
        ended(reported ? std::optional(outcome(v1::Job::CANCELLED)) : std::nullopt);
    cancelled.exit.cancelled_outside = reason;
    const Transition t = worker_ended(job_in(v1::Job::RUNNING, 1), cancelled, at(9));
    EXPECT_EQ(t.job.state(), v1::Job::CANCELLED) << reported;
    EXPECT_EQ(t.job.worker_crashes(), 0u);
    ASSERT_GE(t.events.size(), 2u);
    EXPECT_EQ(t.events[t.events.size() - 2].state_change().message(), reason);
    const Transition asked =
        worker_ended(job_in(v1::Job::RUNNING, 1, /*cancel_requested=*/true), cancelled, at(9));
    EXPECT_EQ(asked.job.state(), v1::Job::CANCELLED);
    EXPECT_EQ(asked.events[asked.events.size() - 2].state_change().message(), "cancelled");
  }
  // A worker that finished before the scancel reached it keeps its outcome.
  WorkerEnd late = ended(outcome(v1::Job::SUCCEEDED));
  late.exit.cancelled_outside = reason;
  EXPECT_EQ(worker_ended(job_in(v1::Job::RUNNING, 1), late, at(9)).job.state(), v1::Job::SUCCEEDED);
}

// A node failure (the executor's interruption) re-queues without a crash.
TEST(JobState, AnExecutorsInterruptionReQueuesTheJobWithoutCountingACrash) {
  WorkerEnd lost = ended(std::nullopt);
  lost.interruption = "Slurm job 7 ended NODE_FAIL (its node failed or it was preempted)";
  const Transition t = worker_ended(job_in(v1::Job::RUNNING, 1), lost, at(9));
  EXPECT_EQ(t.job.state(), v1::Job::QUEUED);
  EXPECT_EQ(t.job.worker_crashes(), 0u);
  EXPECT_NE(t.events.back().state_change().message().find("NODE_FAIL"), std::string::npos)
      << t.events.back().state_change().message();
  // The node's going down signalled the worker, which reported CANCELLED:
  // still the executor's interruption, unless ldem asked for the cancel.
  lost.exit.interrupted_by = lost.interruption;
  lost.outcome = outcome(v1::Job::CANCELLED);
  EXPECT_EQ(worker_ended(job_in(v1::Job::RUNNING, 1), lost, at(9)).job.state(), v1::Job::QUEUED);
  EXPECT_EQ(worker_ended(job_in(v1::Job::RUNNING, 1, true), lost, at(9)).job.state(),
            v1::Job::CANCELLED);
  // A result it finished with before the node failed counts.
  lost.outcome = outcome(v1::Job::SUCCEEDED);
  lost.result.emplace().set_size_bytes(1234);
  EXPECT_EQ(worker_ended(job_in(v1::Job::RUNNING, 1), lost, at(9)).job.state(), v1::Job::SUCCEEDED);
}

TEST(JobState, ProgressAndExpiryChangeTheRecordButNotTheState) {
  v1::Progress p;
  p.set_step(7);
  std::vector<v1::JobEvent> events(2);
  events[0].set_warning("w");
  const Transition t = progress(job_in(v1::Job::RUNNING, 1), p, 60, events, at(3));
  EXPECT_EQ(t.job.state(), v1::Job::RUNNING);
  EXPECT_EQ(t.job.progress().step(), 7u);
  EXPECT_EQ(t.job.checkpoint_step(), 60u);
  EXPECT_EQ(t.events.size(), 2u);
  EXPECT_EQ(t.job.update_time().seconds(), 3);
  const Transition expired = expire_result(job_in(v1::Job::SUCCEEDED, 1), at(4));
  EXPECT_TRUE(expired.job.result().expired());
  EXPECT_TRUE(expired.events.empty());
}

}  // namespace
}  // namespace ldem::server::job_state
