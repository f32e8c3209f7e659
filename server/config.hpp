// SPDX-License-Identifier: Apache-2.0
// The daemon's configuration: a DaemonConfig text-format file
// (proto/ldem/v1/daemon_config.proto documents every key and its default),
// command-line overrides, then the defaults for whatever is still unset.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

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
/// True when the host of `address` is a loopback one (127.x, localhost, [::1]).
bool is_loopback(const std::string& address);
/// What to warn of at every start: the insecure_allow_* settings in effect.
std::vector<std::string> exposure_warnings(const v1::DaemonConfig& config);
/// The admission's figure per lattice node for the default node limit: a
/// node's state with damage and the dilatation term, with room to spare.
inline constexpr std::uint64_t kAdmissionBytesPerNode = 256;

/// `address` with its host replaced by 127.0.0.1 (the port kept).
std::string loopback_address(const std::string& address);

}  // namespace ldem::server
