// SPDX-License-Identifier: Apache-2.0
#include "retention.hpp"

#include <algorithm>
#include <cstdint>

#include "proto_convert.hpp"

namespace ldem::server {

std::vector<Expiry> results_to_expire(const std::vector<v1::Job>& succeeded,
                                      const v1::RetentionPolicy& policy,
                                      const google::protobuf::Timestamp& now) {
  std::vector<Expiry> out;
  if (policy.max_age_days() <= 0 && policy.max_total_bytes() == 0) return out;
  std::vector<const v1::Job*> kept;
  for (const v1::Job& job : succeeded) {
    if (!job.result().expired()) kept.push_back(&job);
  }
  std::stable_sort(kept.begin(), kept.end(), [](const v1::Job* a, const v1::Job* b) {
    return seconds_between(b->end_time(), a->end_time()) < 0;  // oldest first
  });
  std::uint64_t total = 0;
  for (const v1::Job* job : kept) total += job->result().size_bytes();
  for (const v1::Job* job : kept) {
    const double age_days = seconds_between(job->end_time(), now) / 86400;
    const bool too_old = policy.max_age_days() > 0 && age_days > policy.max_age_days();
    const bool too_much = policy.max_total_bytes() > 0 && total > policy.max_total_bytes();
    if (!too_old && !too_much) continue;
    out.push_back({job->job_id(), too_old});
    total -= job->result().size_bytes();
  }
  return out;
}

std::vector<std::string> records_to_delete(const std::vector<v1::Job>& ended,
                                           const v1::RetentionPolicy& policy,
                                           const google::protobuf::Timestamp& now) {
  std::vector<std::string> out;
  if (!(policy.job_record_max_age_days() > 0)) return out;
  for (const v1::Job& job : ended) {
    if (seconds_between(job.end_time(), now) / 86400 > policy.job_record_max_age_days()) {
      out.push_back(job.job_id());
    }
  }
  return out;
}

}  // namespace ldem::server
