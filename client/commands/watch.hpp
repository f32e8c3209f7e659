// SPDX-License-Identifier: Apache-2.0
// Following a job to its end and fetching its result: `watch`, and
// `submit --watch --fetch`.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "commands/commands.hpp"
#include "remote/connection.hpp"

namespace ldem::cli {

struct WatchOptions {
  std::string job_id;
  std::string fetch;  // empty: do not fetch; else a file or directory
  bool fetch_requested = false;
  std::string retry_for = "5m";  // how long to keep reconnecting
  std::uint64_t from_sequence = 1;
};

/// Follows the job to its outcome (0 SUCCEEDED, 5 FAILED, 6 CANCELLED; 4 when
/// the daemon cannot be reached, 7 for an unknown job) and, when asked and
/// the job SUCCEEDED, fetches its result. Returns the exit code.
int watch_job(Connection& connection, const WatchOptions& options, const GlobalOptions& global);

/// Downloads a SUCCEEDED job's result to `given` (a file or directory; empty:
/// the current directory) and prints what was written. Returns the exit code:
/// 5 / 6 for a FAILED / CANCELLED job, 1 for one that has not ended, 7 when
/// the result was removed by the retention policy.
/// Broken streams are resumed for `retry_for`.
int fetch_result(Connection& connection, const v1::Job& job, const std::string& given,
                 std::chrono::milliseconds retry_for, const GlobalOptions& global);

/// Adds --fetch / --retry-for to a command that watches.
void add_watch_options(CLI::App& cmd, WatchOptions& options);

}  // namespace ldem::cli
