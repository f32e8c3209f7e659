// SPDX-License-Identifier: Apache-2.0
// `executor: "slurm"`: each job attempt is one Slurm batch job running
// `ldemd worker --start-file ... --events-file ...` on a compute node; its
// start message, event spool, log, checkpoint and result live on the shared
// directory (docs/slurm.md). Slurm's job id is kept in the job's record
// (WorkerRecord.slurm_job_id), so a restarted daemon follows the same job.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "executor.hpp"
#include "job_paths.hpp"
#include "ldem/v1/daemon_config.pb.h"
#include "slurm_commands.hpp"

namespace ldem::server {

class SlurmExecutor final : public Executor {
 public:
  /// Creates the shared directory's results/ and checkpoints/ and the batch
  /// script, and checks that sbatch runs. `config` has its defaults applied;
  /// `ldemd` is the binary the nodes run. Fails kUnavailable naming what is
  /// missing.
  static Result<std::unique_ptr<SlurmExecutor>> create(const v1::DaemonConfig& config,
                                                       std::filesystem::path ldemd);
  /// Where job files go: under slurm.shared_dir.
  static JobPaths paths(const v1::DaemonConfig& config);

  Result<std::unique_ptr<Worker>> launch(const std::string& job_id) override;
  Result<std::unique_ptr<Worker>> adopt(const std::string& job_id,
                                        const v1::WorkerRecord& record) override;

  // For its workers (thread-safe):
  enum class Presence { Active, Ended, Unknown };
  /// Whether the Slurm job has ended, from one squeue of every job followed,
  /// run at most every poll interval. Unknown: squeue failed (slurmctld
  /// down), which is not an end.
  Presence presence(std::uint64_t slurm_job_id);
  void follow(std::uint64_t slurm_job_id);
  void unfollow(std::uint64_t slurm_job_id);
  /// scancel in the background: SIGTERM to the batch step when `graceful`
  /// (the worker checkpoints and reports CANCELLED; a job still pending is
  /// removed), else the job is killed.
  void cancel(std::uint64_t slurm_job_id, bool graceful);
  /// Lets the held job run (scontrol release).
  Status release(std::uint64_t slurm_job_id);
  /// How the ended job ended (scontrol, then sacct when accounting keeps it).
  WorkerExit end_of(std::uint64_t slurm_job_id);
  std::chrono::duration<double> poll_interval() const { return poll_interval_; }
  const JobPaths& job_paths() const { return paths_; }

 private:
  SlurmExecutor(const v1::DaemonConfig& config, std::filesystem::path ldemd);

  const v1::SlurmConfig settings_;
  const std::filesystem::path ldemd_, batch_script_;
  const std::uint32_t threads_;
  const std::uint64_t memory_limit_bytes_;
  const JobPaths paths_;
  const std::chrono::duration<double> poll_interval_;

  std::mutex mutex_;  // the fields below
  std::set<std::uint64_t> followed_;
  std::map<std::uint64_t, std::string> states_;                     // from the last squeue
  std::optional<std::chrono::steady_clock::time_point> polled_at_;  // none: poll now
  bool last_poll_failed_ = false;
};

}  // namespace ldem::server
