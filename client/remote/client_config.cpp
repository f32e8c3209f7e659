// SPDX-License-Identifier: Apache-2.0
#include "remote/client_config.hpp"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

namespace ldem::cli {
namespace {

namespace fs = std::filesystem;

std::string trim(std::string_view text) {
  std::size_t begin = 0, end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin]))) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  return std::string(text.substr(begin, end - begin));
}

struct FileValue {
  std::string value;
  std::string where;  // "<file>:<line>"
};

/// The config file's keys; a missing file is no keys at all.
Result<std::map<std::string, FileValue>> read_config_file(const fs::path& path, bool& found) {
  static const char* const kKeys[] = {"server",  "token",           "token_file", "tls",
                                      "ca_cert", "tls_server_name", "timeout"};
  std::map<std::string, FileValue> values;
  std::ifstream in(path);
  found = static_cast<bool>(in);
  if (!found) return values;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = path.string() + ":" + std::to_string(number);
    const std::string content = trim(line.substr(0, line.find('#')));
    if (content.empty()) continue;
    const auto equals = content.find('=');
    if (equals == std::string::npos) {
      return Status(StatusCode::kInvalidArgument,
                    where + ": expected `key = value`, got `" + content + "`", "BAD_CONFIG");
    }
    const std::string key = trim(content.substr(0, equals));
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known) {
      return Status(StatusCode::kInvalidArgument,
                    where + ": unknown key `" + key +
                        "` (known: server, token, token_file, tls, ca_cert, tls_server_name, "
                        "timeout)",
                    "BAD_CONFIG");
    }
    values[key] = {trim(content.substr(equals + 1)), where};
  }
  return values;
}

Result<bool> parse_bool(const std::string& text, const std::string& where) {
  if (text == "true" || text == "yes" || text == "1") return true;
  if (text == "false" || text == "no" || text == "0") return false;
  return Status(StatusCode::kInvalidArgument,
                where + ": tls must be true or false, got `" + text + "`", "BAD_CONFIG");
}

fs::path expand_home(const std::string& path, const EnvironmentLookup& env) {
  if (path.rfind("~/", 0) == 0) {
    if (const auto home = env("HOME")) return fs::path(*home) / path.substr(2);
  }
  return path;
}

/// The token in `path`, trimmed; warns when other users may read the file.
Result<std::string> read_token_file(const fs::path& path, const std::string& where,
                                    std::vector<std::string>& warnings) {
  std::ifstream in(path);
  if (!in) {
    const bool missing = errno == ENOENT;
    return Status(
        missing ? StatusCode::kNotFound : StatusCode::kUnavailable,
        path.string() + " (token file, from " + where + "): cannot read: " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  const std::string token = trim(text.str());
  if (token.empty()) {
    return Status(StatusCode::kInvalidArgument,
                  path.string() + " (token file, from " + where + "): is empty", "BAD_CONFIG");
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && (st.st_mode & (S_IRGRP | S_IROTH)) != 0) {
    warnings.push_back("token file " + path.string() +
                       " can be read by other users (chmod 600 it)");
  }
  return token;
}

}  // namespace

std::optional<std::string> process_environment(const char* name) {
  const char* value = std::getenv(name);
  if (value == nullptr) return std::nullopt;
  return std::string(value);
}

fs::path default_config_path(const EnvironmentLookup& env) {
  if (const auto xdg = env("XDG_CONFIG_HOME"); xdg && !xdg->empty()) {
    return fs::path(*xdg) / "ldem" / "config";
  }
  const auto home = env("HOME");
  return fs::path(home ? *home : ".") / ".config" / "ldem" / "config";
}

Result<std::chrono::milliseconds> parse_duration(const std::string& text) {
  const std::string t = trim(text);
  std::size_t used = 0;
  double number = 0;
  try {
    number = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  const std::string unit = t.substr(used);
  double scale = 0;
  if (unit.empty() || unit == "s") {
    scale = 1000;
  } else if (unit == "ms") {
    scale = 1;
  } else if (unit == "m") {
    scale = 60'000;
  } else if (unit == "h") {
    scale = 3'600'000;
  }
  if (used == 0 || scale == 0 || !std::isfinite(number) || number <= 0) {
    return Status(StatusCode::kInvalidArgument,
                  "`" + text + "` is not a duration (e.g. 30s, 500ms, 2m, 1h)", "BAD_DURATION");
  }
  return std::chrono::milliseconds(static_cast<long long>(std::ceil(number * scale)));
}

Result<ConnectionSettings> resolve_connection(const ConnectionFlags& flags,
                                              const EnvironmentLookup& env) {
  ConnectionSettings s;
  s.config_file = default_config_path(env);
  auto file = read_config_file(s.config_file, s.config_file_found);
  if (!file.ok()) return file.status();
  const auto& config = file.value();
  const auto from_file = [&](const char* key) -> const FileValue* {
    const auto it = config.find(key);
    return it == config.end() ? nullptr : &it->second;
  };

  if (!flags.server.empty()) {
    s.server = flags.server;
    s.server_origin.where = "--server";
  } else if (const auto v = env("LDEM_SERVER"); v && !v->empty()) {
    s.server = *v;
    s.server_origin.where = "LDEM_SERVER";
  } else if (const FileValue* f = from_file("server")) {
    s.server = f->value;
    s.server_origin.where = f->where;
  }

  if (!flags.token.empty() && !flags.token_file.empty()) {
    return Status(StatusCode::kInvalidArgument, "give --token or --token-file, not both",
                  "BAD_FLAGS");
  }
  if (!flags.token.empty()) {
    s.token = flags.token;
    s.token_origin.where = "--token";
  } else if (!flags.token_file.empty()) {
    auto token = read_token_file(flags.token_file, "--token-file", s.warnings);
    if (!token.ok()) return token.status();
    s.token = token.value();
    s.token_origin.where = "--token-file " + flags.token_file;
  } else if (const auto v = env("LDEM_TOKEN"); v && !v->empty()) {
    s.token = trim(*v);
    s.token_origin.where = "LDEM_TOKEN";
  } else if (const FileValue* f = from_file("token_file")) {
    const fs::path path = expand_home(f->value, env);
    auto token = read_token_file(path, f->where, s.warnings);
    if (!token.ok()) return token.status();
    s.token = token.value();
    s.token_origin.where = f->where + " (token_file " + path.string() + ")";
  } else if (const FileValue* f = from_file("token")) {
    s.token = f->value;
    s.token_origin.where = f->where;
  } else {
    s.token_origin.where = "none";
  }

  if (flags.tls) {
    s.tls = *flags.tls;
    s.tls_origin.where = "--tls";
  } else if (const FileValue* f = from_file("tls")) {
    auto tls = parse_bool(f->value, f->where);
    if (!tls.ok()) return tls.status();
    s.tls = tls.value();
    s.tls_origin.where = f->where;
  }
  if (!flags.ca_cert.empty()) {
    s.ca_cert = flags.ca_cert;
  } else if (const FileValue* f = from_file("ca_cert")) {
    s.ca_cert = expand_home(f->value, env).string();
  }
  if (!s.ca_cert.empty() && !s.tls) {
    // A CA certificate only makes sense with TLS: asking for one asks for TLS.
    s.tls = true;
    s.tls_origin.where = flags.ca_cert.empty() ? "ca_cert" : "--ca-cert";
  }
  if (!flags.tls_server_name.empty()) {
    s.tls_server_name = flags.tls_server_name;
  } else if (const FileValue* f = from_file("tls_server_name")) {
    s.tls_server_name = f->value;
  }

  if (!flags.timeout.empty()) {
    auto timeout = parse_duration(flags.timeout);
    if (!timeout.ok()) {
      return Status(StatusCode::kInvalidArgument, "--timeout: " + timeout.status().message(),
                    "BAD_FLAGS");
    }
    s.timeout = timeout.value();
    s.timeout_origin.where = "--timeout";
  } else if (const FileValue* f = from_file("timeout")) {
    auto timeout = parse_duration(f->value);
    if (!timeout.ok()) {
      return Status(StatusCode::kInvalidArgument, f->where + ": " + timeout.status().message(),
                    "BAD_CONFIG");
    }
    s.timeout = timeout.value();
    s.timeout_origin.where = f->where;
  }
  return s;
}

}  // namespace ldem::cli
