// SPDX-License-Identifier: Apache-2.0
// Where workers run (DaemonConfig.executor): local processes or Slurm jobs.
// The scheduler starts and re-adopts workers only through this.
#pragma once

#include <memory>
#include <string>

#include "common/status.hpp"
#include "ldem/v1/service.pb.h"
#include "worker.hpp"

namespace ldem::server {

class Executor {
 public:
  virtual ~Executor() = default;
  /// Starts a worker for `job_id` with a fresh event spool; it runs the job
  /// once it gets send_start(). Fails WORKER_START_FAILED.
  virtual Result<std::unique_ptr<Worker>> launch(const std::string& job_id) = 0;
  /// The worker a previous daemon started, as `record` names it, read on
  /// from `record.events_offset()`. Fails kNotFound when it cannot be
  /// followed and was stopped (its job may start again), any other code when
  /// it may still run unfollowed (the daemon must not start).
  virtual Result<std::unique_ptr<Worker>> adopt(const std::string& job_id,
                                                const v1::WorkerRecord& record) = 0;
};

}  // namespace ldem::server
