// SPDX-License-Identifier: Apache-2.0
// Runs the ldemctl binary under test (LDEMCTL_PATH, defined for tests/client/)
// and captures what it prints and its exit code.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace ldem::testing {

struct CliOutcome {
  int exit_code = -1;
  std::string output;  // stdout, and stderr too when asked for
};

/// Runs `ldemctl ARGS` through the shell; `output` is stdout, and stderr too
/// when `with_stderr`.
inline CliOutcome run_ldemctl(const std::string& args, bool with_stderr = true) {
  CliOutcome o;
  const std::string cmd =
      std::string(LDEMCTL_PATH) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return o;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) o.output.append(buf, n);
  const int status = pclose(p);
  o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return o;
}

}  // namespace ldem::testing
