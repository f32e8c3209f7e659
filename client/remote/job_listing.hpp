// SPDX-License-Identifier: Apache-2.0
// ListJobs page after page: what `list`, `fetch --label` and job id prefixes
// all need.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "commands/commands.hpp"
#include "remote/connection.hpp"

namespace ldem::cli {

/// The caller's jobs matching `request`'s filters, newest first, reading
/// pages until there are none or `limit` jobs (0: no limit). Nullopt after
/// printing why a call failed (`exit_code` set).
std::optional<std::vector<v1::Job>> list_jobs(Connection& connection, v1::ListJobsRequest request,
                                              std::size_t limit, const GlobalOptions& global,
                                              int& exit_code);

}  // namespace ldem::cli
