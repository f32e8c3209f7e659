// SPDX-License-Identifier: Apache-2.0
// `ldemctl config`: the connection settings in force and where each came from
// (a flag, the environment, the config file, or the default). Never prints
// the token itself.
#include <cstdio>

#include "commands/scenario_input.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"
#include "remote/client_config.hpp"

namespace ldem::cli {

void add_config_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "config", "Show the server settings in force and where each one comes from");
  cmd->footer(
      "Each setting comes from its flag, else the environment (LDEM_SERVER, LDEM_TOKEN), else\n"
      "the config file, else the default. The config file ($XDG_CONFIG_HOME/ldem/config, or\n"
      "~/.config/ldem/config) holds `key = value` lines: server, token_file, token, tls,\n"
      "ca_cert, tls_server_name, timeout.\n\n"
      "Examples:\n  ldemctl config\n  LDEM_SERVER=sim.example.org:50551 ldemctl config -o json");
  cmd->callback([&global, &exit_code] {
    const auto s = resolve_connection(global.connection, process_environment);
    if (!s.ok()) {
      print_status(s.status(), global);
      exit_code = s.status().code() == StatusCode::kNotFound ? kExitNotFound : kExitUsage;
      return;
    }
    const double timeout = double(s->timeout.count()) / 1000;
    if (global.json()) {
      const std::string json = JsonObject()
                                   .string("config_file", s->config_file.string())
                                   .boolean("config_file_found", s->config_file_found)
                                   .string("server", s->server)
                                   .string("server_from", s->server_origin.where)
                                   .boolean("token_set", !s->token.empty())
                                   .string("token_from", s->token_origin.where)
                                   .boolean("tls", s->tls)
                                   .string("tls_from", s->tls_origin.where)
                                   .string("ca_cert", s->ca_cert)
                                   .string("tls_server_name", s->tls_server_name)
                                   .number("timeout_seconds", timeout, "%.9g")
                                   .string("timeout_from", s->timeout_origin.where)
                                   .str();
      std::printf("%s\n", json.c_str());
    } else {
      std::printf("config file:     %s (%s)\n", s->config_file.c_str(),
                  s->config_file_found ? "read" : "not found");
      std::printf("server:          %s (from %s)\n", s->server.c_str(),
                  s->server_origin.where.c_str());
      std::printf("token:           %s\n",
                  s->token.empty() ? "none" : ("set (from " + s->token_origin.where + ")").c_str());
      std::printf("tls:             %s (from %s)\n", s->tls ? "on" : "off",
                  s->tls_origin.where.c_str());
      if (!s->ca_cert.empty()) std::printf("ca_cert:         %s\n", s->ca_cert.c_str());
      if (!s->tls_server_name.empty()) {
        std::printf("tls_server_name: %s\n", s->tls_server_name.c_str());
      }
      std::printf("timeout:         %.9g s (from %s)\n", timeout, s->timeout_origin.where.c_str());
    }
    for (const std::string& w : s->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
