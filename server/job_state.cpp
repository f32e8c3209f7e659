// SPDX-License-Identifier: Apache-2.0
#include "job_state.hpp"

#include <signal.h>

#include <cmath>
#include <cstdio>

#include "proto_convert.hpp"

namespace ldem::server::job_state {
namespace {

v1::JobEvent state_change(v1::Job::State state, int attempt, std::string message,
                          const v1::Failure* failure = nullptr) {
  v1::JobEvent e;
  e.set_attempt(attempt);
  auto* change = e.mutable_state_change();
  change->set_state(state);
  change->set_attempt(attempt);
  change->set_message(std::move(message));
  if (failure) *change->mutable_failure() = *failure;
  return e;
}

// Every transition starts from the job as it was, touched now.
Transition from(const v1::Job& job, const Timestamp& now) {
  Transition t;
  t.job = job;
  *t.job.mutable_update_time() = now;
  return t;
}

// The last two events of every job: its terminal state and the outcome.
void end(Transition& t, v1::Job::State state, const std::string& message, const Timestamp& now) {
  v1::Job& job = t.job;
  job.set_state(state);
  *job.mutable_end_time() = now;
  const v1::Failure* failure = state == v1::Job::FAILED ? &job.failure() : nullptr;
  t.events.push_back(state_change(state, job.attempt(), message, failure));
  v1::JobEvent outcome;
  outcome.set_attempt(job.attempt());
  outcome.mutable_outcome()->set_state(state);
  if (failure) *outcome.mutable_outcome()->mutable_failure() = *failure;
  if (state == v1::Job::SUCCEEDED) *outcome.mutable_outcome()->mutable_result() = job.result();
  t.events.push_back(std::move(outcome));
  t.actions.remove_checkpoint = true;
}

void fail(Transition& t, v1::Failure failure, const Timestamp& now) {
  *t.job.mutable_failure() = std::move(failure);
  end(t, v1::Job::FAILED, t.job.failure().message(), now);
}

std::string crash_message(const WorkerEnd& end) {
  std::string message = "the worker process " + end.exit.describe() + " before it finished";
  if (end.exit.signal == SIGKILL) {
    message += " (SIGKILL comes from an operator or the kernel's out-of-memory killer)";
  }
  if (!end.exit.stderr_tail.empty()) message += ": " + end.exit.stderr_tail;
  if (end.memory_limit_bytes > 0) {
    message += "; its memory limit was " + std::to_string(end.memory_limit_bytes) +
               " bytes (worker_memory_limit_bytes)";
  }
  return message;
}

// "; resumes from the checkpoint at step N", or nothing without one.
std::string resume_note(const v1::Job& job) {
  return job.checkpoint_step() > 0
             ? "; resumes from the checkpoint at step " + std::to_string(job.checkpoint_step())
             : "";
}

// A running job the daemon stopped under (`why`): back to QUEUED, counting
// the stop only when the attempt wrote no new checkpoint, FAILED after
// `max_attempts` such stops in a row.
void interrupted(Transition& t, std::uint32_t max_attempts, const std::string& why,
                 const Timestamp& now) {
  const v1::Job& job = t.job;
  const bool progressed = job.checkpoint_step() > job.attempt_start_step();
  const std::uint32_t stalled = progressed ? 0 : job.interruptions_without_progress() + 1;
  t.job.set_interruptions_without_progress(stalled);
  if (stalled >= max_attempts) {
    fail(t,
         make_failure("TOO_MANY_ATTEMPTS",
                      why + ": the daemon stopped " + std::to_string(stalled) +
                          " times in a row while the job ran without writing a new checkpoint; "
                          "max_attempts is " +
                          std::to_string(max_attempts)),
         now);
    return;
  }
  t.job.set_state(v1::Job::QUEUED);
  t.events.push_back(
      state_change(v1::Job::QUEUED, job.attempt(), "re-queued: " + why + resume_note(t.job)));
}

}  // namespace

bool is_terminal(v1::Job::State state) {
  return state == v1::Job::SUCCEEDED || state == v1::Job::FAILED || state == v1::Job::CANCELLED;
}

Result<Transition> start(const v1::Job& job, bool resume, const Timestamp& now) {
  if (job.state() != v1::Job::QUEUED) {
    return Status(
        StatusCode::kFailedPrecondition,
        "job " + job.job_id() + " is " + v1::Job::State_Name(job.state()) + ", not QUEUED",
        "NOT_QUEUED");
  }
  Transition t = from(job, now);
  t.job.set_attempt(job.attempt() + 1);
  t.job.set_attempt_start_step(resume ? job.checkpoint_step() : 0);
  t.job.set_state(v1::Job::RUNNING);
  *t.job.mutable_start_time() = now;
  std::string message = "attempt " + std::to_string(t.job.attempt());
  if (resume) {
    message += ", resuming from the checkpoint at step " + std::to_string(job.checkpoint_step());
  }
  t.events.push_back(state_change(v1::Job::RUNNING, t.job.attempt(), message));
  t.actions.spawn_worker = true;
  return t;
}

Transition spawn_failed(const v1::Job& job, const Status& why, const Timestamp& now) {
  Transition t = from(job, now);
  fail(t, failure_from(why), now);
  return t;
}

Transition progress(const v1::Job& job, const std::optional<v1::Progress>& progress,
                    const std::optional<std::uint64_t>& checkpoint_step,
                    std::vector<v1::JobEvent> events, const Timestamp& now) {
  Transition t = from(job, now);
  if (progress) *t.job.mutable_progress() = *progress;
  if (checkpoint_step) t.job.set_checkpoint_step(*checkpoint_step);
  t.events = std::move(events);
  return t;
}

Transition worker_ended(const v1::Job& job, const WorkerEnd& end_of_worker, const Timestamp& now) {
  if (job.state() != v1::Job::RUNNING) return Transition{job, {}, {}};  // deleted or settled
  Transition t = from(job, now);
  t.job.clear_worker();
  const auto& outcome = end_of_worker.outcome;
  const std::uint32_t crashes = job.worker_crashes() + 1;
  // A node failure or preemption signals the worker first: the CANCELLED it
  // reports then is the executor's stop, not the job's end.
  const bool stopped_by_executor = !end_of_worker.exit.interrupted_by.empty() && outcome &&
                                   outcome->state() == v1::Job::CANCELLED;
  if (end_of_worker.daemon_stopping && !job.cancel_requested()) {
    interrupted(t, end_of_worker.policy.max_attempts, "the daemon is shutting down", now);
  } else if (!end_of_worker.interruption.empty() && (!outcome || stopped_by_executor) &&
             !job.cancel_requested()) {
    interrupted(t, end_of_worker.policy.max_attempts, end_of_worker.interruption, now);
  } else if (!end_of_worker.exit.cancelled_outside.empty() && !job.cancel_requested() &&
             (!outcome || outcome->state() == v1::Job::CANCELLED)) {
    // An operator's scancel: not a crash to retry, and said so.
    end(t, v1::Job::CANCELLED, end_of_worker.exit.cancelled_outside, now);
  } else if (!outcome && !job.cancel_requested() &&
             crashes < end_of_worker.policy.max_worker_crashes) {
    const double backoff =
        end_of_worker.policy.crash_backoff_seconds * std::pow(2.0, double(crashes - 1));
    t.job.set_worker_crashes(crashes);
    t.job.set_state(v1::Job::QUEUED);
    t.actions.backoff_seconds = backoff;
    char wait[32];
    std::snprintf(wait, sizeof wait, "%g", backoff);
    t.events.push_back(state_change(
        v1::Job::QUEUED, job.attempt(),
        "re-queued after worker crash " + std::to_string(crashes) + " of " +
            std::to_string(end_of_worker.policy.max_worker_crashes) + " (max_worker_crashes): " +
            crash_message(end_of_worker) + "; starts again in " + wait + " s" + resume_note(job)));
  } else if (outcome && outcome->state() == v1::Job::SUCCEEDED && end_of_worker.result) {
    *t.job.mutable_result() = *end_of_worker.result;
    end(t, v1::Job::SUCCEEDED, "finished", now);
  } else if (outcome && outcome->state() == v1::Job::SUCCEEDED) {
    fail(t, end_of_worker.result_failure, now);
  } else if (outcome && outcome->state() == v1::Job::FAILED) {
    fail(t, outcome->failure(), now);
  } else if (outcome || job.cancel_requested()) {
    end(t, v1::Job::CANCELLED, "cancelled", now);
  } else {
    t.job.set_worker_crashes(crashes);
    fail(t,
         make_failure("WORKER_CRASHED",
                      crash_message(end_of_worker) + " (crash " + std::to_string(crashes) +
                          " of max_worker_crashes " +
                          std::to_string(end_of_worker.policy.max_worker_crashes) + ")"),
         now);
  }
  return t;
}

Result<Transition> cancel(const v1::Job& job, const Timestamp& now) {
  if (is_terminal(job.state())) {
    return Status(StatusCode::kFailedPrecondition,
                  "job " + job.job_id() + " is already " + v1::Job::State_Name(job.state()),
                  "JOB_ALREADY_ENDED");
  }
  Transition t = from(job, now);
  t.job.set_cancel_requested(true);
  if (job.state() == v1::Job::QUEUED) {
    end(t, v1::Job::CANCELLED, "cancelled while queued", now);
  } else {
    t.actions.signal_worker = true;
  }
  return t;
}

Transition recover(const v1::Job& job, std::uint32_t max_attempts, const Timestamp& now) {
  Transition t = from(job, now);
  t.job.set_cancel_requested(false);
  t.job.clear_worker();
  interrupted(t, max_attempts, "the daemon stopped during attempt " + std::to_string(job.attempt()),
              now);
  return t;
}

Transition expire_result(const v1::Job& job, const Timestamp& now) {
  Transition t = from(job, now);
  t.job.mutable_result()->set_expired(true);
  return t;
}

}  // namespace ldem::server::job_state
