// SPDX-License-Identifier: Apache-2.0
// Which queued job runs next. Priority orders an owner's own jobs only;
// across owners the one served least recently goes first, so that a
// `priority: 2147483647` or a thousand submits of one owner cannot hold the
// others back (HTCondor's and Slurm's fair share, in its simplest form).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ldem/v1/service.pb.h"

namespace ldem::server {

/// Owner -> when a job of theirs last started (a counter that grows with
/// every start; an owner never served is absent and goes first).
using LastStarts = std::map<std::string, std::uint64_t>;

/// From each owner's next job (JobStore::queue_heads(), oldest first), the
/// one to start: its owner's last start is the oldest; ties go to the oldest
/// job. None when `heads` is empty.
std::optional<v1::Job> pick_fair_share(const std::vector<v1::Job>& heads,
                                       const LastStarts& last_starts);

}  // namespace ldem::server
