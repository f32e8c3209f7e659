// SPDX-License-Identifier: Apache-2.0
// ldemctl: the command line of ldem. Parses, dispatches, maps outcomes to
// the documented exit codes; the commands live in commands/.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>

#include "commands/commands.hpp"
#include "exit_codes.hpp"

int main(int argc, char** argv) {
  using namespace ldem::cli;
  CLI::App app{"ldemctl: run and inspect Lattice Discrete Element Method simulations"};
  app.footer(kExitCodeHelp);
  app.require_subcommand(1);
  app.set_version_flag("--version", LDEM_VERSION);
  GlobalOptions global;
  app.add_flag("-q,--quiet", global.quiet, "Print only errors and requested data");
  app.add_option("--format", global.format, "Output: table (for people) or json (for scripts)")
      ->check(CLI::IsMember({"table", "json"}));
  int exit_code = kExitOk;
  add_run_command(app, global, exit_code);
  add_validate_command(app, global, exit_code);
  add_compare_command(app, global, exit_code);
  spdlog::set_level(spdlog::level::warn);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "error: out of memory: the scenario needs more memory than this machine has "
                 "(`ldemctl validate` prints the estimate)\n");
    return kExitError;
  }
  return exit_code;
}
