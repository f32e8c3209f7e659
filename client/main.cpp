// SPDX-License-Identifier: Apache-2.0
// ldemctl: the command line of ldem. Parses, dispatches, maps outcomes to
// the documented exit codes; the commands live in commands/.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <new>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/info.hpp"
#include "common/nearest_name.hpp"
#include "exit_codes.hpp"

namespace {

/// Flags that every command accepts, before or after its name (fallthrough).
void add_global_options(CLI::App& app, ldem::cli::GlobalOptions& global) {
  app.add_flag("-q,--quiet", global.quiet, "Print only errors and the data asked for");
  // The type name lists the choices (help, completion); the check need not repeat them.
  // A file name here is the old `run`/`fetch -o FILE`: say where the file goes now.
  const CLI::Validator formats(
      [](std::string& value) -> std::string {
        if (value == "table" || value == "json") return {};
        return "-o is the output format, table or json, got \"" + value +
               "\" (run and fetch take their file as an argument or --out FILE)";
      },
      "");
  app.add_option("-o,--output", global.format,
                 "Output: table (for people) or json (for scripts), for every command")
      ->check(formats)
      ->type_name("table|json")
      ->group("Output");
  app.add_option("--format", global.format,
                 "The same as -o table|json (in `export`, --format is the file format)")
      ->check(formats)
      ->type_name("table|json")
      ->group("Output");

  ldem::cli::ConnectionFlags& c = global.connection;
  const char* server = "Server (flags, else LDEM_SERVER / LDEM_TOKEN, else ~/.config/ldem/config)";
  app.add_option("--server", c.server, "ldemd address host:port (default 127.0.0.1:50551)")
      ->group(server);
  app.add_option("--token-file", c.token_file, "Read the bearer token from FILE")
      ->type_name("FILE")
      ->group(server);
  app.add_option("--token", c.token,
                 "Bearer token (other users can see it in `ps`: prefer --token-file or "
                 "LDEM_TOKEN)")
      ->group(server);
  app.add_flag_function(
         "--tls,!--no-tls", [&c](std::int64_t count) { c.tls = count > 0; },
         "Use TLS (the system's CA roots unless --ca-cert); --no-tls overrides the config file")
      ->group(server);
  app.add_option("--ca-cert", c.ca_cert,
                 "PEM file of the CA that signed the server (implies --tls)")
      ->type_name("FILE")
      ->group(server);
  app.add_option("--tls-server-name", c.tls_server_name,
                 "Name to check the server's certificate against (default: the host)")
      ->group(server);
  app.add_option("--timeout", c.timeout,
                 "Deadline of each request, e.g. 30s, 500ms, 2m (default 30s); streams "
                 "(watch, fetch) wait for their connection this long")
      ->group(server);
}

// `ldemctl bogus`: say so and name the nearest command, as git does.
std::string unknown_command(const CLI::App& app, const std::string& name) {
  std::vector<std::string> commands;
  std::string listed;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands.push_back(sub->get_name());
    listed += (listed.empty() ? "" : ", ") + sub->get_name();
  }
  const auto nearest = ldem::nearest_name(name, commands);
  return "error: unknown command \"" + name + "\"" +
         (nearest ? "; did you mean \"" + *nearest + "\"?" : "") + "\nCommands: " + listed +
         "\nRun ldemctl --help for more information.\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ldem::cli;
  CLI::App app{"ldemctl: run and inspect Lattice Discrete Element Method simulations"};
  app.footer(std::string("Examples:\n"
                         "  ldemctl validate examples/sim1.textproto\n"
                         "  ldemctl submit examples/sim1.textproto --watch --fetch results/\n"
                         "  ldemctl list --state RUNNING\n"
                         "  ldemctl run examples/sim1.textproto results/sim1.h5\n\n") +
             kExitCodeHelp);
  app.require_subcommand(1);
  // Usage errors start with "error:", like every other error ldemctl prints.
  app.failure_message([](const CLI::App* root, const CLI::Error& e) {
    // The help to point at is that of the command being parsed.
    std::string command = "ldemctl";
    for (const CLI::App* sub = root; !sub->get_subcommands().empty();) {
      sub = sub->get_subcommands().front();
      command += " " + sub->get_name();
    }
    return "error: " + std::string(e.what()) + "\nRun " + command +
           " --help for more information.\n";
  });
  app.fallthrough();
  app.set_version_flag("--version", LDEM_VERSION);
  GlobalOptions global;
  add_global_options(app, global);
  int exit_code = kExitOk;
  add_submit_command(app, global, exit_code);
  add_watch_command(app, global, exit_code);
  add_list_command(app, global, exit_code);
  add_get_command(app, global, exit_code);
  add_cancel_command(app, global, exit_code);
  add_delete_command(app, global, exit_code);
  add_fetch_command(app, global, exit_code);
  add_validate_command(app, global, exit_code);
  add_run_command(app, global, exit_code);
  add_compare_command(app, global, exit_code);
  add_study_command(app, global, exit_code);
  add_export_command(app, global, exit_code);
  add_info_command(app, global, exit_code);
  add_config_command(app, global, exit_code);
  add_completion_command(app, global, exit_code);
  spdlog::set_level(spdlog::level::warn);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const std::vector<std::string> rest = app.remaining();
    if (!rest.empty() && app.get_subcommands().empty() && rest.front().front() != '-') {
      std::fputs(unknown_command(app, rest.front()).c_str(), stderr);
      return kExitUsage;
    }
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
