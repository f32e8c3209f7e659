// SPDX-License-Identifier: Apache-2.0
// The retention policy's choice of results to remove, on job records alone.
#include "retention.hpp"

#include <gtest/gtest.h>

namespace ldem::server {
namespace {

constexpr std::int64_t kDay = 86400;

v1::Job finished(const std::string& id, std::int64_t end_seconds, std::uint64_t bytes,
                 bool expired = false) {
  v1::Job job;
  job.set_job_id(id);
  job.set_state(v1::Job::SUCCEEDED);
  job.mutable_end_time()->set_seconds(end_seconds);
  job.mutable_result()->set_size_bytes(bytes);
  job.mutable_result()->set_expired(expired);
  return job;
}

google::protobuf::Timestamp at(std::int64_t seconds) {
  google::protobuf::Timestamp t;
  t.set_seconds(seconds);
  return t;
}

std::vector<std::string> ids(const std::vector<Expiry>& expiries) {
  std::vector<std::string> out;
  for (const Expiry& e : expiries) out.push_back(e.job_id + (e.too_old ? ":old" : ":size"));
  return out;
}

const std::vector<v1::Job> kJobs = {finished("new", 9 * kDay, 100), finished("old", 1 * kDay, 100),
                                    finished("middle", 5 * kDay, 100),
                                    finished("gone", 0, 100, /*expired=*/true)};

TEST(Retention, AnEmptyPolicyRemovesNothing) {
  EXPECT_TRUE(results_to_expire(kJobs, v1::RetentionPolicy{}, at(10 * kDay)).empty());
}

TEST(Retention, ResultsOlderThanMaxAgeGo) {
  v1::RetentionPolicy policy;
  policy.set_max_age_days(4.5);  // at day 10: "old" (9 days) and "middle" (5 days)
  EXPECT_EQ(ids(results_to_expire(kJobs, policy, at(10 * kDay))),
            (std::vector<std::string>{"old:old", "middle:old"}));
}

TEST(Retention, OverTheByteLimitTheOldestGoUntilTheRestFits) {
  v1::RetentionPolicy policy;
  policy.set_max_total_bytes(150);  // 300 bytes not yet expired: two must go
  EXPECT_EQ(ids(results_to_expire(kJobs, policy, at(10 * kDay))),
            (std::vector<std::string>{"old:size", "middle:size"}));
  policy.set_max_total_bytes(300);  // they fit; an expired result counts for nothing
  EXPECT_TRUE(results_to_expire(kJobs, policy, at(10 * kDay)).empty());
}

TEST(Retention, BothLimitsTogether) {
  v1::RetentionPolicy policy;
  policy.set_max_age_days(6);       // "old" is too old
  policy.set_max_total_bytes(100);  // then "middle" for the size
  EXPECT_EQ(ids(results_to_expire(kJobs, policy, at(10 * kDay))),
            (std::vector<std::string>{"old:old", "middle:size"}));
}

// Job records expire like a Kubernetes Job's ttlSecondsAfterFinished: the
// whole record of every job that ended more than the limit ago, expired
// result or not; a non-positive limit keeps every record.
TEST(Retention, RecordsOfJobsEndedLongerAgoThanTheLimitAreDeleted) {
  v1::RetentionPolicy policy;
  EXPECT_TRUE(records_to_delete(kJobs, policy, at(10 * kDay)).empty());
  policy.set_job_record_max_age_days(4.5);  // at day 10: "old", "middle" and "gone"
  EXPECT_EQ(records_to_delete(kJobs, policy, at(10 * kDay)),
            (std::vector<std::string>{"old", "middle", "gone"}));
  policy.set_job_record_max_age_days(-1);
  EXPECT_TRUE(records_to_delete(kJobs, policy, at(10 * kDay)).empty());
}

}  // namespace
}  // namespace ldem::server
