// SPDX-License-Identifier: Apache-2.0
// The job lifecycle as pure functions: (job, input) -> (job', events,
// actions). No database, process, file or clock (the time is an input), so
// each transition is a unit test that runs in microseconds
// (tests/server/job_state_test.cpp). The scheduler reads the job, applies one
// transition, stores job' and its events in one transaction, and only then
// carries out the actions.
//
//   QUEUED --start--> RUNNING --worker exit--> SUCCEEDED | FAILED | CANCELLED
//     |                 |  (a daemon restart leaves it RUNNING: the worker is re-adopted)
//     |                 |  \--daemon stopping its workers / machine restarted--> QUEUED
//     |                 |  \--worker crash (< max_worker_crashes)--> QUEUED (backoff)
//     \--cancel--> CANCELLED   \--cancel--> (cancel_requested; CANCELLED at exit)
#pragma once

#include <google/protobuf/timestamp.pb.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/service.pb.h"
#include "ldem/v1/worker.pb.h"
#include "worker.hpp"

namespace ldem::server::job_state {

using Timestamp = google::protobuf::Timestamp;

bool is_terminal(v1::Job::State state);

/// What the scheduler does once the transition is stored.
struct Actions {
  bool spawn_worker = false;       // run the job's worker (after start)
  bool signal_worker = false;      // SIGTERM the job's running worker (after cancel)
  bool remove_checkpoint = false;  // the job has ended: its checkpoint is of no more use
  double backoff_seconds = 0;      // re-queued after a crash: start it no sooner than this
};

/// The retry policy: what the daemon's config says of crashes and restarts.
struct RetryPolicy {
  std::uint32_t max_attempts = 3;        // daemon stops in a row without a new checkpoint
  std::uint32_t max_worker_crashes = 3;  // crashes of the job's own worker
  double crash_backoff_seconds = 10;     // before the start after the first crash, doubling
};

struct Transition {
  v1::Job job;
  std::vector<v1::JobEvent> events;
  Actions actions;
};

/// QUEUED -> RUNNING as attempt + 1, `resume` saying whether a checkpoint is
/// there to resume from. Any other state is kFailedPrecondition (the job was
/// cancelled or started meanwhile).
Result<Transition> start(const v1::Job& job, bool resume, const Timestamp& now);

/// RUNNING -> FAILED: the worker could not be started.
Transition spawn_failed(const v1::Job& job, const Status& why, const Timestamp& now);

/// A running job's progress and checkpoint, with the worker's events.
Transition progress(const v1::Job& job, const std::optional<v1::Progress>& progress,
                    const std::optional<std::uint64_t>& checkpoint_step,
                    std::vector<v1::JobEvent> events, const Timestamp& now);

/// How a worker ended, as the scheduler found it.
struct WorkerEnd {
  std::optional<v1::WorkerOutcome> outcome;  // none: it died before reporting one
  /// For a SUCCEEDED outcome: the result file's size and hash, or, when it
  /// cannot be read, `result_failure`.
  std::optional<v1::ResultInfo> result;
  v1::Failure result_failure;
  WorkerExit exit;
  std::uint64_t memory_limit_bytes = 0;  // the worker's limit, for a crash's message
  bool daemon_stopping = false;          // the daemon is shutting down and stopped it
  // Not the job's fault, when it left no outcome: the machine restarted
  // under it, or the daemon died before the worker got its job. Empty: none.
  std::string interruption;
  RetryPolicy policy;
};

/// RUNNING -> terminal, or back to QUEUED: when the daemon stopped it at
/// shutdown, or the machine restarted under it, and the job was not cancelled
/// (TOO_MANY_ATTEMPTS instead after max_attempts such stops in a row without a
/// new checkpoint), or when its worker crashed
/// before max_worker_crashes (with a backoff of crash_backoff_seconds x 2^(n-1)
/// after the n-th). A worker cancelled outside ldem (`exit.cancelled_outside`,
/// an operator's scancel) ends its job CANCELLED with that reason, unless it
/// reported another outcome. A job no longer RUNNING (deleted, settled) is
/// left as it is, with no events.
Transition worker_ended(const v1::Job& job, const WorkerEnd& end, const Timestamp& now);

/// AIP-151 cancel: QUEUED -> CANCELLED now; RUNNING is marked and its worker
/// signalled (it becomes CANCELLED when the worker ends). A terminal job is
/// kFailedPrecondition.
Result<Transition> cancel(const v1::Job& job, const Timestamp& now);

/// A job found RUNNING when the daemon starts whose worker cannot be
/// re-adopted (no record or spool of it): back to QUEUED, or FAILED with TOO_MANY_ATTEMPTS once the
/// daemon has stopped `max_attempts` times in a row while the job ran without
/// writing a new checkpoint (a job that checkpoints survives any number).
Transition recover(const v1::Job& job, std::uint32_t max_attempts, const Timestamp& now);

/// The result was removed by the retention policy.
Transition expire_result(const v1::Job& job, const Timestamp& now);

}  // namespace ldem::server::job_state
