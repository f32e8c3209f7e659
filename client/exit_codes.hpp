// SPDX-License-Identifier: Apache-2.0
// The exit codes of ldemctl: documented in --help and the README, and kept.
#pragma once

#include "common/status.hpp"

namespace ldem::cli {

enum ExitCode : int {
  kExitOk = 0,
  kExitError = 1,            // an internal or I/O error
  kExitUsage = 2,            // bad command line
  kExitInvalidScenario = 3,  // the scenario has syntax errors or fails validation
  kExitUnreachable = 4,      // the server cannot be reached
  kExitJobFailed = 5,        // the run failed (e.g. unstable)
  kExitCancelled = 6,        // the run was cancelled (Ctrl-C, or a server cancel)
  kExitNotFound = 7,         // a file or job does not exist
};

inline constexpr const char* kExitCodeHelp =
    "Exit codes: 0 success, 1 internal or I/O error, 2 usage error, 3 invalid scenario,\n"
    "4 server unreachable, 5 job failed, 6 cancelled, 7 not found.";

/// The exit code for a failed operation's status.
inline int exit_code_for(const Status& status) {
  switch (status.code()) {
    case StatusCode::kOk:
      return kExitOk;
    case StatusCode::kInvalidArgument:
      return kExitInvalidScenario;
    case StatusCode::kNotFound:
      return kExitNotFound;
    case StatusCode::kCancelled:
      return kExitCancelled;
    case StatusCode::kFailedPrecondition:
    case StatusCode::kResourceExhausted:
      return kExitJobFailed;
    case StatusCode::kUnavailable:
    case StatusCode::kInternal:
    case StatusCode::kDataLoss:
      return kExitError;
  }
  return kExitError;
}

}  // namespace ldem::cli
