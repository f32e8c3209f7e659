// SPDX-License-Identifier: Apache-2.0
#include "fair_share.hpp"

namespace ldem::server {

std::optional<v1::Job> pick_fair_share(const std::vector<v1::Job>& heads,
                                       const LastStarts& last_starts) {
  const v1::Job* best = nullptr;
  std::uint64_t best_start = 0;
  for (const v1::Job& job : heads) {
    const auto it = last_starts.find(job.owner());
    const std::uint64_t start = it == last_starts.end() ? 0 : it->second;
    // Strictly earlier: among equals the first (oldest) head wins.
    if (!best || start < best_start) {
      best = &job;
      best_start = start;
    }
  }
  if (!best) return std::nullopt;
  return *best;
}

}  // namespace ldem::server
