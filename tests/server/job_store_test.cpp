// SPDX-License-Identifier: Apache-2.0
// The SQLite job store and the event log on a real database in a temp dir.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>

#include "event_log.hpp"
#include "job_store.hpp"

namespace ldem::server {
namespace {

namespace fs = std::filesystem;

class Store : public ::testing::Test {
 protected:
  Store() {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("ldem-store-" + std::to_string(rd()));
    fs::create_directories(dir_);
    auto opened = JobStore::open(dir_ / "jobs.sqlite3");
    EXPECT_TRUE(opened.ok()) << opened.status().to_string();
    store_ = std::move(opened).value();
  }
  ~Store() override {
    store_.reset();
    fs::remove_all(dir_);
  }
  v1::Job add(const std::string& id, int priority = 0, const std::string& owner = "",
              const std::string& request_id = "") {
    v1::Job job;
    job.set_job_id(id);
    job.set_owner(owner);
    job.set_state(v1::Job::QUEUED);
    job.set_priority(priority);
    job.set_request_id(request_id);
    auto inserted = store_->insert(job, v1::Scenario{}, {});
    EXPECT_TRUE(inserted.ok());
    return inserted->job;
  }
  fs::path dir_;
  std::unique_ptr<JobStore> store_;
};

// The job ids of each owner's next queued job, oldest head first.
std::vector<std::string> head_ids(JobStore& store) {
  const auto heads = store.queue_heads();
  EXPECT_TRUE(heads.ok()) << heads.status().to_string();
  std::vector<std::string> ids;
  if (!heads.ok()) return ids;
  for (const v1::Job& job : heads.value()) ids.push_back(job.job_id());
  return ids;
}

TEST_F(Store, EachOwnersNextJobIsTheirHighestPriorityThenTheirOldest) {
  add("a", 0);
  add("b", 5);
  add("c", 5);
  add("d", -1);
  add("e", 0, "other");
  add("f", 9, "other");
  EXPECT_EQ(head_ids(*store_), (std::vector<std::string>{"b", "f"}));
  v1::Job b = *store_->get("b").value();
  b.set_state(v1::Job::RUNNING);
  ASSERT_TRUE(store_->commit("b", &b, {}).ok());
  EXPECT_EQ(head_ids(*store_), (std::vector<std::string>{"c", "f"}));
  ASSERT_TRUE(store_->remove("e").ok());
  ASSERT_TRUE(store_->remove("f").ok());
  EXPECT_EQ(store_->count_queued("").value(), 3u);
  EXPECT_EQ(store_->count_by_state().value()[v1::Job::RUNNING], 1u);
}

TEST_F(Store, ARequestIdIsUniquePerOwner) {
  add("first", 0, "alice", "r1");
  v1::Job again;
  again.set_job_id("second");
  again.set_owner("alice");
  again.set_request_id("r1");
  auto inserted = store_->insert(again, v1::Scenario{}, {});
  ASSERT_TRUE(inserted.ok());
  EXPECT_FALSE(inserted->created);
  EXPECT_EQ(inserted->job.job_id(), "first");
  EXPECT_EQ(store_->find_by_request("alice", "r1").value()->job_id(), "first");
  EXPECT_FALSE(store_->find_by_request("bob", "r1").value());
  add("bobs", 0, "bob", "r1");
  EXPECT_EQ(store_->find_by_request("bob", "r1").value()->job_id(), "bobs");
}

TEST_F(Store, ItSurvivesReopeningWithEverythingCommitted) {
  add("kept");
  store_.reset();
  auto reopened = JobStore::open(dir_ / "jobs.sqlite3");
  ASSERT_TRUE(reopened.ok());
  EXPECT_TRUE(reopened.value()->get("kept").value());
}

// Overwrites page 2 of the closed database, the jobs table's root (page 1
// holds the schema). The last connection to close checkpoints the WAL into
// the file, so the file holds every job.
void damage_jobs_table(const fs::path& file) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(4096);
  const std::string garbage(4096, '\xab');
  f.write(garbage.data(), std::streamsize(garbage.size()));
}

TEST_F(Store, ADamagedDatabaseIsRefusedAtOpenWithTheWayOut) {
  for (const char* id : {"a", "b", "c", "d", "e"}) add(id);
  store_.reset();
  damage_jobs_table(dir_ / "jobs.sqlite3");
  const auto reopened = JobStore::open(dir_ / "jobs.sqlite3");
  ASSERT_FALSE(reopened.ok());
  EXPECT_EQ(reopened.status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(reopened.status().reason(), "DATABASE_CORRUPT");
  EXPECT_NE(reopened.status().message().find(".recover"), std::string::npos)
      << reopened.status().message();
}

TEST_F(Store, APageDamagedWhileServingIsAnErrorNotAnEmptyAnswer) {
  for (const char* id : {"a", "b", "c", "d", "e"}) add(id);
  ASSERT_EQ(store_->list(ListQuery{}).value().jobs.size(), 5u);
  store_.reset();
  auto reopened = JobStore::open(dir_ / "jobs.sqlite3");
  ASSERT_TRUE(reopened.ok()) << reopened.status().to_string();
  store_ = std::move(reopened).value();
  damage_jobs_table(dir_ / "jobs.sqlite3");  // after the check at open, before any read
  const auto listed = store_->list(ListQuery{});
  ASSERT_FALSE(listed.ok()) << "read " << listed.value().jobs.size() << " jobs of a damaged table";
  EXPECT_EQ(listed.status().code(), StatusCode::kDataLoss) << listed.status().to_string();
  EXPECT_FALSE(store_->get("c").ok());
  EXPECT_FALSE(store_->queue_heads().ok());
}

// "w<i>", built by appending (GCC 12 warns falsely on "w" + std::to_string(i)).
std::string warning_text(int i) {
  std::string text = "w";
  text += std::to_string(i);
  return text;
}

TEST_F(Store, TheEventLogNumbersEventsAndServesThemFromMemoryAndFromTheDatabase) {
  add("job");
  EventLog log(*store_, /*memory_events_per_job=*/4);
  for (int i = 0; i < 10; ++i) {
    v1::JobEvent e;
    e.set_warning(warning_text(i));
    ASSERT_TRUE(log.publish("job", {e}).ok());
  }
  EXPECT_EQ(store_->last_sequence("job").value(), 10u);
  const auto all = log.read("job", 1, 100).value();  // older than memory: from the database
  ASSERT_EQ(all.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(all[i].sequence(), std::uint64_t(i + 1));
    EXPECT_EQ(all[i].warning(), warning_text(i));
  }
  const auto recent = log.read("job", 8, 100).value();  // in memory
  ASSERT_EQ(recent.size(), 3u);
  EXPECT_EQ(recent[0].sequence(), 8u);
  EXPECT_TRUE(log.read("job", 11, 100).value().empty());
}

TEST_F(Store, AWaiterIsWokenByTheNextEventAndNotBefore) {
  add("job");
  EventLog log(*store_);
  struct Counter final : LogWaiter {
    std::atomic<int> wakes{0};
    void wake() override { ++wakes; }
  };
  auto waiter = std::make_shared<Counter>();
  EXPECT_TRUE(log.wait("job", 1, waiter).value());
  EXPECT_EQ(waiter->wakes, 0);
  v1::JobEvent e;
  e.set_warning("x");
  ASSERT_TRUE(log.publish("job", {e}).ok());
  EXPECT_EQ(waiter->wakes, 1);
  EXPECT_FALSE(log.wait("job", 1, waiter).value());  // already there: read instead
  EXPECT_TRUE(log.wait("job", 2, waiter).value());
  log.forget("job");  // deleted: waiters are woken to find out
  EXPECT_EQ(waiter->wakes, 2);
}

}  // namespace
}  // namespace ldem::server
