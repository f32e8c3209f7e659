// SPDX-License-Identifier: Apache-2.0
// One worker process as the daemon sees it: spawned (or, after a restart of
// the daemon, re-adopted) with the job's WorkerStart, its event spool tailed
// for WorkerEvents, signalled to cancel, waited for.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common/status.hpp"
#include "framing.hpp"
#include "worker.hpp"

namespace ldem::server {

class WorkerProcess final : public Worker {
 public:
  /// Starts `binary worker --fd 3 --events-fd 4` in a session of its own
  /// (it outlives the daemon), with a socket on fd 3, the event spool
  /// `spool_path` (truncated) on fd 4 and its stderr in `stderr_path`, and
  /// limits its address space to `memory_limit_bytes` (0: no limit). The job
  /// reaches it with send_start(). Needs Linux >= 5.3 (pidfds).
  static Result<std::unique_ptr<WorkerProcess>> spawn(const std::filesystem::path& binary,
                                                      std::uint64_t memory_limit_bytes,
                                                      const std::filesystem::path& spool_path,
                                                      const std::filesystem::path& stderr_path);
  /// The worker a previous daemon started, as `record` names it, read from
  /// its spool at `record.events_offset()`. A worker that has ended (or a pid
  /// now held by another process) is adopted as ended: its spool is read to
  /// the end. Fails kNotFound when the spool cannot be read (a worker still
  /// running is then killed: nobody could follow it), kInternal when a
  /// process that may be the worker cannot be watched (no pidfd).
  static Result<std::unique_ptr<WorkerProcess>> adopt(const v1::WorkerRecord& record,
                                                      const std::filesystem::path& spool_path,
                                                      const std::filesystem::path& stderr_path);
  ~WorkerProcess() override;
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  /// Sends the job and closes the socket; the worker waits for it, and exits
  /// without it if the daemon dies first.
  Status send_start(const v1::WorkerStart& start) override;
  /// What a restarted daemon needs to find this process again; its
  /// events_offset is the spool offset read so far.
  v1::WorkerRecord record() const override;
  /// Spool bytes taken by the events read so far (record()'s events_offset).
  std::uint64_t events_read() const override { return reader_.consumed(); }
  std::string name() const override { return "pid " + std::to_string(pid_); }
  pid_t pid() const { return pid_; }
  /// True when the process was running when adopted (or was spawned).
  bool alive_at_start() const override { return pidfd_ >= 0; }
  /// True when a previous daemon started it.
  bool adopted() const override { return !child_; }
  /// False for a worker recorded before the machine last booted.
  bool from_this_boot() const override;

  /// Blocks for the next event in the spool; none once the worker has ended
  /// and its spool is read (a torn last frame is dropped), the spool holds
  /// bytes that do not parse, or detach() was called.
  std::optional<v1::WorkerEvent> next_event() override;
  /// True when next_event() has one ready without waiting.
  bool has_event_ready() const override { return reader_.has_buffered_message(); }
  /// Sends `signal` to the worker (SIGTERM: cancel; SIGKILL: stop now). Safe
  /// from any thread; never reaches a process that reused the pid.
  void signal(int signal) override;
  /// Stops reading and leaves the process running (the daemon is exiting);
  /// next_event() returns none soon after, and the destructor leaves it be.
  void detach() override { detached_ = true; }
  bool detached() const override { return detached_; }
  /// Waits until the worker has ended and, when it is this daemon's child,
  /// reaps it.
  WorkerExit wait() override;

 private:
  WorkerProcess(pid_t pid, int pidfd, bool child, int spool_fd, std::uint64_t offset,
                std::filesystem::path stderr_path)
      : pid_(pid),
        pidfd_(pidfd),
        child_(child),
        spool_fd_(spool_fd),
        reader_(spool_fd, offset),
        stderr_path_(std::move(stderr_path)) {}
  pid_t pid_;
  int pidfd_;   // -1: ended before it was adopted
  bool child_;  // spawned by this daemon (it can be reaped and its exit read)
  int spool_fd_;
  int start_fd_ = -1;  // the socket the job goes over, until send_start()
  MessageReader reader_;
  std::filesystem::path stderr_path_;
  std::uint64_t start_ticks_ = 0;
  std::string boot_id_;
  std::atomic<bool> detached_{false};
  bool ended_ = false;  // the process has ended: what the spool holds is all
  std::mutex mutex_;    // reaped_
  bool reaped_ = false;
};

}  // namespace ldem::server
