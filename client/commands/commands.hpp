// SPDX-License-Identifier: Apache-2.0
// ldemctl's subcommands: each registers its options and its action.
#pragma once

#include <CLI/CLI.hpp>

namespace ldem::cli {

/// Options every command shares.
struct GlobalOptions {
  bool quiet = false;
  std::string format = "table";  // table | json
};

/// Each adds its subcommand to `app`; the action stores its exit code in `exit_code`.
void add_run_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_validate_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_compare_command(CLI::App& app, const GlobalOptions& global, int& exit_code);

}  // namespace ldem::cli
