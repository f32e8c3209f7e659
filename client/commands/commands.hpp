// SPDX-License-Identifier: Apache-2.0
// ldemctl's subcommands: each registers its options and its action.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "remote/client_config.hpp"

namespace ldem::cli {

/// Options every command shares.
struct GlobalOptions {
  bool quiet = false;
  std::string format = "table";  // table | json (-o, or its alias --format)
  ConnectionFlags connection;    // used by the commands that talk to ldemd

  bool json() const { return format == "json"; }
};

/// Each adds its subcommand to `app`; the action stores its exit code in `exit_code`.
void add_run_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_validate_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_compare_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_export_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_submit_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_watch_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_list_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_get_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_cancel_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_delete_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_fetch_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
void add_config_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
/// `ldemctl completion bash`: the completion script, generated from `app` itself.
void add_completion_command(CLI::App& app, const GlobalOptions& global, int& exit_code);
/// `ldemctl study plan|run` (commands/study.hpp).
void add_study_command(CLI::App& app, const GlobalOptions& global, int& exit_code);

}  // namespace ldem::cli
