// SPDX-License-Identifier: Apache-2.0
// Where ldemctl finds the daemon and how it proves who it is: each setting
// from the command line, else the environment (LDEM_SERVER, LDEM_TOKEN),
// else the config file (~/.config/ldem/config), else the default.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "common/status.hpp"

namespace ldem::cli {

/// The daemon's default address (DaemonConfig.listen_address).
inline constexpr const char* kDefaultServer = "127.0.0.1:50551";
inline constexpr std::chrono::milliseconds kDefaultTimeout{30'000};

/// What the command line said about the connection; empty or nullopt means
/// "not given", so that the environment and the config file may decide.
struct ConnectionFlags {
  std::string server;
  std::string token;
  std::string token_file;
  std::optional<bool> tls;
  std::string ca_cert;
  std::string tls_server_name;
  std::string timeout;  // a duration: "30s", "500ms", "2m", "1h" or plain seconds
};

/// One resolved setting's value and where it came from, for `ldemctl config`
/// and for error messages ("127.0.0.1:50551 (from LDEM_SERVER)").
struct Origin {
  std::string where = "default";  // "--server", "LDEM_SERVER", "<file>:<line>", "default"
};

struct ConnectionSettings {
  std::string server = kDefaultServer;
  Origin server_origin;
  std::string token;  // empty: no authorization metadata
  Origin token_origin;
  bool tls = false;
  Origin tls_origin;
  std::string ca_cert;  // PEM file; empty: the system's roots (with TLS)
  std::string tls_server_name;
  std::chrono::milliseconds timeout = kDefaultTimeout;
  Origin timeout_origin;
  std::filesystem::path config_file;  // the file consulted (it may not exist)
  bool config_file_found = false;
  /// Warnings for people (e.g. a token file other users can read).
  std::vector<std::string> warnings;
};

/// Reads an environment variable; nullopt when unset. Injected for tests.
using EnvironmentLookup = std::function<std::optional<std::string>(const char*)>;

/// The process's environment.
std::optional<std::string> process_environment(const char* name);

/// The config file: $XDG_CONFIG_HOME/ldem/config, else $HOME/.config/ldem/config.
std::filesystem::path default_config_path(const EnvironmentLookup& env);

/// Resolves every setting by precedence: flags, then LDEM_SERVER / LDEM_TOKEN,
/// then the config file, then the defaults. The config file holds lines
/// `key = value` ('#' starts a comment) with keys server, token, token_file,
/// tls, ca_cert, tls_server_name and timeout. A token file is read here (its
/// content, trimmed, is the token). kInvalidArgument names the flag or the
/// file and line of a bad value or unknown key; kNotFound a missing token file.
Result<ConnectionSettings> resolve_connection(const ConnectionFlags& flags,
                                              const EnvironmentLookup& env);

/// "30s", "500ms", "2m", "1h" or "12.5" (seconds) as milliseconds;
/// kInvalidArgument for anything else or a value <= 0.
Result<std::chrono::milliseconds> parse_duration(const std::string& text);

}  // namespace ldem::cli
