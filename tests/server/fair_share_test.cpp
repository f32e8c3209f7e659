// SPDX-License-Identifier: Apache-2.0
// pick_fair_share(): across owners the one served least recently goes first,
// whatever the priorities; ties go to the oldest head.
#include "fair_share.hpp"

#include <gtest/gtest.h>

namespace ldem::server {
namespace {

v1::Job head(const std::string& id, const std::string& owner, int priority) {
  v1::Job job;
  job.set_job_id(id);
  job.set_owner(owner);
  job.set_priority(priority);
  return job;
}

TEST(FairShare, NoHeadsNoJob) { EXPECT_FALSE(pick_fair_share({}, {}).has_value()); }

TEST(FairShare, AnOwnerNeverServedGoesFirstWhateverTheOthersPriority) {
  const std::vector<v1::Job> heads{head("a1", "alice", 2147483647), head("b1", "bob", 0)};
  EXPECT_EQ(pick_fair_share(heads, {{"alice", 1}})->job_id(), "b1");
  EXPECT_EQ(pick_fair_share(heads, {{"alice", 5}, {"bob", 7}})->job_id(), "a1");
}

TEST(FairShare, AmongOwnersEquallyServedTheOldestHeadWins) {
  const std::vector<v1::Job> heads{head("c1", "carol", 0), head("a1", "alice", 9),
                                   head("b1", "bob", 9)};
  EXPECT_EQ(pick_fair_share(heads, {})->job_id(), "c1");
}

// Three owners with endless queues take turns: each start goes to the owner
// served longest ago, so no owner waits for more than the others' one job each.
TEST(FairShare, OwnersTakeTurnsRoundRobin) {
  const std::vector<std::string> owners{"alice", "bob", "carol"};
  LastStarts last;
  std::uint64_t clock = 0;
  std::vector<std::string> order;
  for (int i = 0; i < 9; ++i) {
    std::vector<v1::Job> heads;
    for (const std::string& o : owners) heads.push_back(head(o + std::to_string(i), o, 100));
    const auto next = pick_fair_share(heads, last);
    ASSERT_TRUE(next);
    order.push_back(next->owner());
    last[next->owner()] = ++clock;
  }
  for (std::size_t i = 3; i < order.size(); ++i) EXPECT_EQ(order[i], order[i - 3]) << i;
  EXPECT_NE(order[0], order[1]);
  EXPECT_NE(order[1], order[2]);
  EXPECT_NE(order[0], order[2]);
}

}  // namespace
}  // namespace ldem::server
