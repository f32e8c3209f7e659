// SPDX-License-Identifier: Apache-2.0
// Runs a program with an argument vector (posix_spawnp, never a shell) and
// collects what it prints: how the daemon talks to sbatch, squeue, scancel.
#pragma once

#include <string>
#include <vector>

#include "common/status.hpp"

namespace ldem::server {

struct CommandOutput {
  int exit_code = -1;  // -1: killed by a signal
  std::string out, err;
};

/// Runs `argv[0]` (looked up in PATH) with `argv`, the daemon's environment
/// and stdin from /dev/null, and waits for it. Fails kUnavailable when it
/// cannot be started (not installed); a non-zero exit is an output, not an
/// error.
Result<CommandOutput> run_command(const std::vector<std::string>& argv);

/// "sbatch --parsable ...": the program and its arguments, for messages.
std::string command_line(const std::vector<std::string>& argv);

}  // namespace ldem::server
