// SPDX-License-Identifier: Apache-2.0
// Job ids by any unique prefix, as git and docker take object ids: `ldemctl
// get 7f3c` for job 7f3c2a1e....
#pragma once

#include <string>

#include "commands/commands.hpp"
#include "remote/connection.hpp"

namespace ldem::cli {

/// Job ids are 32 hex digits (server/job_service.cpp).
inline constexpr std::size_t kJobIdLength = 32;

/// Replaces a shorter `job_id` by the one id of the caller's jobs that starts
/// with it (a full-length id is taken as it is, without a call). False after
/// printing why when none or several do (exit 7, or 2 listing the matches) or
/// the listing fails.
bool resolve_job_id(Connection& connection, std::string& job_id, const GlobalOptions& global,
                    int& exit_code);

}  // namespace ldem::cli
