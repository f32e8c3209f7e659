// SPDX-License-Identifier: Apache-2.0
// What the Slurm executor says to Slurm and reads back, as pure functions:
// the sbatch argument vector, sbatch's job id, squeue's states, and how a
// job ended from scontrol (or sacct, with accounting) as a WorkerExit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.hpp"
#include "worker.hpp"

namespace ldem::server {

/// One worker's batch job.
struct SbatchRequest {
  std::string job_id;                    // ldem's job: the Slurm job is named ldem-<job_id>
  std::filesystem::path batch_script;    // runs its arguments (`exec "$@"`)
  std::vector<std::string> worker_argv;  // ldemd worker --start-file ... --events-file ...
  std::filesystem::path output;          // the worker's stdout and stderr
  std::filesystem::path working_directory;
  std::string partition, account;       // empty: the cluster's defaults
  std::uint32_t cpus_per_task = 0;      // 0: Slurm's default
  std::uint64_t memory_bytes = 0;       // 0: Slurm's default
  std::vector<std::string> extra_args;  // slurm.sbatch_extra_args, as given
};

/// `sbatch --parsable --hold --no-requeue ...`: held until the daemon has
/// recorded the Slurm job id and written the start file (then `scontrol
/// release`); never requeued by Slurm (the daemon resumes a job whose node
/// failed from its checkpoint, as a new Slurm job).
std::vector<std::string> sbatch_arguments(const SbatchRequest& request);

/// The job id in `sbatch --parsable`'s output ("123" or "123;cluster").
Result<std::uint64_t> parse_sbatch_job_id(std::string_view out);

/// `squeue -h -t all -o "%i %T"` lines: job id -> state (RUNNING, ...).
std::map<std::uint64_t, std::string> parse_squeue_states(std::string_view out);

/// True for the states of a job that has not ended (PENDING, RUNNING,
/// COMPLETING, SUSPENDED, REQUEUED, ...).
bool slurm_state_is_active(std::string_view state);

/// How a Slurm job ended, from `scontrol show job -o <id>` or
/// `sacct -n -X -P -o State,ExitCode,Reason -j <id>`.
struct SlurmJobEnd {
  std::string state;   // COMPLETED, FAILED, CANCELLED, NODE_FAIL, ...
  std::string reason;  // scontrol's Reason (None, NonZeroExitCode, ...)
  int exit_code = -1, signal = 0;
};
std::optional<SlurmJobEnd> parse_scontrol_job(std::string_view out);
std::optional<SlurmJobEnd> parse_sacct_job(std::string_view out);

/// The WorkerExit of Slurm job `slurm_job_id` that ended as `end` (none:
/// Slurm no longer knows it): a node failure or preemption is an
/// interruption, a Slurm CANCELLED a cancel from outside ldem, anything else
/// a crash described with its state and exit code.
WorkerExit slurm_worker_exit(std::uint64_t slurm_job_id, const std::optional<SlurmJobEnd>& end);

}  // namespace ldem::server
