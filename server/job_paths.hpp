// SPDX-License-Identifier: Apache-2.0
// Where a job's files live: under the data directory, or under the shared
// directory that compute nodes see (executor: "slurm").
#pragma once

#include <filesystem>
#include <string>

namespace ldem::server {

struct JobPaths {
  std::filesystem::path results, checkpoints;
  std::filesystem::path result(const std::string& job_id) const {
    return results / (job_id + ".h5");
  }
  std::filesystem::path checkpoint(const std::string& job_id) const {
    return checkpoints / (job_id + ".ckpt");
  }
  /// The running worker's stderr (its tail goes into a crash's failure reason).
  std::filesystem::path worker_log(const std::string& job_id) const {
    return checkpoints / (job_id + ".worker.log");
  }
  /// The running worker's events, appended by it and tailed by the daemon.
  std::filesystem::path events_spool(const std::string& job_id) const {
    return checkpoints / (job_id + ".events");
  }
  /// A Slurm worker's WorkerStart, written once its Slurm job is recorded.
  std::filesystem::path worker_start(const std::string& job_id) const {
    return checkpoints / (job_id + ".start");
  }
};

}  // namespace ldem::server
