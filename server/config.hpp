// SPDX-License-Identifier: Apache-2.0
// The daemon's configuration: a DaemonConfig text-format file
// (proto/ldem/v1/daemon_config.proto documents every key and its default),
// command-line overrides, then the defaults for whatever is still unset.
#pragma once

#include <filesystem>
#include <string>

#include "common/status.hpp"
#include "ldem/v1/daemon_config.pb.h"

namespace ldem::server {

/// Parses a DaemonConfig file. Unknown keys and syntax errors are
/// kInvalidArgument naming `<path>:<line>:<column>`.
Result<v1::DaemonConfig> load_config(const std::filesystem::path& path);

/// Merges the keys set in `overrides` over `base` (proto3 presence: a key
/// counts as set when it is not zero or empty).
void apply_overrides(v1::DaemonConfig& base, const v1::DaemonConfig& overrides);

/// Fills every unset key with its documented default.
void apply_defaults(v1::DaemonConfig& config);

/// Checks the values of a config with defaults applied: each bad key is a
/// FieldViolation (`log_format: must be "text" or "json", got "xml"`).
Status check_config(const v1::DaemonConfig& config);

/// True when neither TLS nor tokens are configured: the daemon then serves
/// only on loopback.
bool is_open_access(const v1::DaemonConfig& config);

/// `address` with its host replaced by 127.0.0.1 (the port kept).
std::string loopback_address(const std::string& address);

}  // namespace ldem::server
