// SPDX-License-Identifier: Apache-2.0
// A job's worker as the scheduler sees it, wherever it runs (a local process,
// a Slurm job): the job sent to it, its event spool tailed, a cancel sent,
// its end waited for (server/README.md, "The worker seam").
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "common/status.hpp"
#include "ldem/v1/service.pb.h"
#include "ldem/v1/worker.pb.h"

namespace ldem::server {

/// How a worker ended.
struct WorkerExit {
  int exit_code = -1;  // when it exited
  int signal = 0;      // when a signal ended it
  // False for a re-adopted worker: only a parent learns how a process ended.
  bool status_known = true;
  // Set by an executor that knows more than an exit status ("ended as Slurm
  // job 12 in state FAILED ..."); describe() then says this.
  std::string how;
  // Set when the worker was stopped by something that is not the job's
  // fault (a node failure, preemption): the job resumes as after a reboot.
  std::string interrupted_by;
  // Set when the worker was cancelled outside ldem (an operator's scancel):
  // the job ends CANCELLED with this reason instead of being retried.
  std::string cancelled_outside;
  std::string describe() const;  // "exited with code 1", "killed by signal 9 (Killed)"
  std::string stderr_tail;       // the last lines the worker wrote to stderr
};

/// The last non-empty lines of a file (a worker's stderr), at most about
/// 1 KiB, joined by "; ".
std::string last_lines(const std::filesystem::path& path);

class Worker {
 public:
  virtual ~Worker() = default;

  /// Sends the job; the worker waits for it. Called once, after the job's
  /// record names this worker (record()), so that a daemon that dies in
  /// between leaves a worker that never runs the job.
  virtual Status send_start(const v1::WorkerStart& start) = 0;
  /// What a restarted daemon needs to find this worker again; its
  /// events_offset is the spool offset read so far.
  virtual v1::WorkerRecord record() const = 0;
  /// Spool bytes taken by the events read so far (record()'s events_offset).
  virtual std::uint64_t events_read() const = 0;
  /// For logs: "pid 123", "Slurm job 45".
  virtual std::string name() const = 0;
  /// True when the worker was running (or queued to run) when adopted, or
  /// was started by this daemon.
  virtual bool alive_at_start() const = 0;
  /// True when a previous daemon started it.
  virtual bool adopted() const = 0;
  /// False for a worker recorded before the machine last booted.
  virtual bool from_this_boot() const = 0;

  /// Blocks for the next event in the spool; none once the worker has ended
  /// and its spool is read (a torn last frame is dropped), the spool holds
  /// bytes that do not parse, or detach() was called.
  virtual std::optional<v1::WorkerEvent> next_event() = 0;
  /// True when next_event() has one ready without waiting.
  virtual bool has_event_ready() const = 0;
  /// SIGTERM: cancel (the worker writes a last checkpoint and its outcome);
  /// SIGKILL: stop now. Safe from any thread; does not block for long.
  virtual void signal(int signal) = 0;
  /// Stops reading and leaves the worker running (the daemon is exiting);
  /// next_event() returns none soon after, and the destructor leaves it be.
  virtual void detach() = 0;
  virtual bool detached() const = 0;
  /// Waits until the worker has ended and says how.
  virtual WorkerExit wait() = 0;
};

}  // namespace ldem::server
