// SPDX-License-Identifier: Apache-2.0
// `ldemctl config`: the connection settings in force and where each came from
// (a flag, the environment, the config file, or the default). Never prints
// the token itself.
#include <cstdio>

#include "commands/scenario_input.hpp"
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
      std::printf(
          "{\"config_file\": %s, \"config_file_found\": %s, \"server\": %s, \"server_from\": %s, "
          "\"token_set\": %s, \"token_from\": %s, \"tls\": %s, \"tls_from\": %s, "
          "\"ca_cert\": %s, \"tls_server_name\": %s, \"timeout_seconds\": %.9g, "
          "\"timeout_from\": %s}\n",
          json_quote(s->config_file.string()).c_str(), s->config_file_found ? "true" : "false",
          json_quote(s->server).c_str(), json_quote(s->server_origin.where).c_str(),
          s->token.empty() ? "false" : "true", json_quote(s->token_origin.where).c_str(),
          s->tls ? "true" : "false", json_quote(s->tls_origin.where).c_str(),
          json_quote(s->ca_cert).c_str(), json_quote(s->tls_server_name).c_str(), timeout,
          json_quote(s->timeout_origin.where).c_str());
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
