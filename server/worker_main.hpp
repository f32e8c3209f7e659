// SPDX-License-Identifier: Apache-2.0
// Worker mode (`ldemd worker --fd N --events-fd M`, or `--start-file F
// --events-file S` in a Slurm job): runs one job in this process and appends
// its events to the job's spool file (framed proto/ldem/v1/worker.proto
// messages, server/README.md), which the daemon tails; the worker does not
// depend on the daemon staying up.
#pragma once

#include <filesystem>

namespace ldem::server {

/// Reads one WorkerStart from the socket `start_fd`, runs it with ldem::run
/// and appends WorkerEvents to `events_fd`, the last one a WorkerOutcome.
/// SIGTERM cancels the run. Returns the process exit code (0 when an outcome
/// was written).
int worker_main(int start_fd, int events_fd);

/// The same with the WorkerStart read from `start_file` (the serialized
/// message, which the daemon writes before it lets the Slurm job run) and the
/// events appended to `events_file`, which must exist.
int worker_main_from_files(const std::filesystem::path& start_file,
                           const std::filesystem::path& events_file);

}  // namespace ldem::server
