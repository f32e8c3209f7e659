// SPDX-License-Identifier: Apache-2.0
// One worker process as the daemon sees it: spawned with the job's
// WorkerStart, read for WorkerEvents, signalled to cancel, reaped.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "common/status.hpp"
#include "framing.hpp"
#include "ldem/v1/worker.pb.h"

namespace ldem::server {

/// How a worker process ended.
struct WorkerExit {
  int exit_code = -1;            // when it exited
  int signal = 0;                // when a signal ended it
  std::string describe() const;  // "exited with code 1", "killed by signal 9 (Killed)"
  std::string stderr_tail;       // the last lines the worker wrote to stderr
};

class WorkerProcess {
 public:
  /// Starts `binary worker --fd 3` in its own process group with a socket on
  /// fd 3 and its stderr in `stderr_path`, limits its address space to
  /// `memory_limit_bytes` (0: no limit) and sends `start`.
  static Result<std::unique_ptr<WorkerProcess>> spawn(const std::filesystem::path& binary,
                                                      const v1::WorkerStart& start,
                                                      std::uint64_t memory_limit_bytes,
                                                      const std::filesystem::path& stderr_path);
  ~WorkerProcess();
  WorkerProcess(const WorkerProcess&) = delete;
  WorkerProcess& operator=(const WorkerProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Blocks for the next event; none once the worker closed its end (it
  /// exited, or died) or sent bytes that do not parse.
  std::optional<v1::WorkerEvent> next_event();
  /// True when next_event() has one ready without blocking.
  bool has_event_ready();
  /// Sends `signal` to the worker (SIGTERM: cancel; SIGKILL: stop now). Safe
  /// from any thread until wait() has returned.
  void signal(int signal);
  /// Reaps the worker, blocking until it exits.
  WorkerExit wait();

 private:
  WorkerProcess(pid_t pid, int fd, std::filesystem::path stderr_path)
      : pid_(pid), fd_(fd), reader_(fd), stderr_path_(std::move(stderr_path)) {}
  pid_t pid_;
  int fd_;
  MessageReader reader_;
  std::filesystem::path stderr_path_;
  std::mutex mutex_;  // reaped_: no signal may reach a pid the system reused
  bool reaped_ = false;
};

}  // namespace ldem::server
