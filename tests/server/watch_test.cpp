// SPDX-License-Identifier: Apache-2.0
// WatchJob under load: many watchers of one running job each get every
// event in order; a watcher that drops and resumes with from_sequence
// misses nothing; a watcher that reads nothing holds up no one.
#include <atomic>
#include <thread>

#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

bool same_events(const std::vector<v1::JobEvent>& a, const std::vector<v1::JobEvent>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].SerializeAsString() != b[i].SerializeAsString()) return false;
  }
  return true;
}

TEST(Watch, FiftyConcurrentWatchersOfOneJobEachReceiveEveryEventInOrder) {
  Daemon daemon;
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, long_scenario(2));
  constexpr int kWatchers = 50;
  std::vector<Watched> seen(kWatchers);
  std::vector<std::thread> threads;
  for (int i = 0; i < kWatchers; ++i) {
    // Half from the start, half joining while the job runs (from 0: late
    // joiners get the stored events first).
    threads.emplace_back([&, i] {
      if (i % 2) std::this_thread::sleep_for(std::chrono::milliseconds(20 * i));
      auto own = daemon.stub();
      seen[i] = watch(*own, job.job_id());
    });
  }
  for (auto& t : threads) t.join();
  const Watched reference = watch(*stub, job.job_id());  // after the end: all from the database
  ASSERT_TRUE(reference.status.ok());
  ASSERT_TRUE(reference.events.back().has_outcome());
  EXPECT_EQ(reference.events.back().outcome().state(), v1::Job::SUCCEEDED);
  EXPECT_GT(reference.events.size(), 100u);
  for (std::size_t k = 0; k < reference.events.size(); ++k) {
    ASSERT_EQ(reference.events[k].sequence(), k + 1);
  }
  for (int i = 0; i < kWatchers; ++i) {
    EXPECT_TRUE(seen[i].status.ok()) << "watcher " << i << ": " << seen[i].status.error_message();
    EXPECT_TRUE(same_events(seen[i].events, reference.events))
        << "watcher " << i << " got " << seen[i].events.size() << " events of "
        << reference.events.size();
  }
}

TEST(Watch, AWatcherThatDisconnectsAndResumesFromSequenceMissesNothing) {
  Daemon daemon;
  auto stub = daemon.stub();
  // Long enough to be running whatever the machine's load; cancelled once
  // the watcher is away, so that the log still ends with an outcome.
  const v1::Job job = submit(*stub, long_scenario(60));
  std::vector<v1::JobEvent> received;
  {
    v1::WatchJobRequest request;
    request.set_job_id(job.job_id());
    auto ctx = context();
    auto reader = stub->WatchJob(ctx.get(), request);
    v1::JobEvent e;
    while (received.size() < 20 && reader->Read(&e)) received.push_back(e);
    ctx->TryCancel();  // the connection drops mid-run
    while (reader->Read(&e)) {
    }
    reader->Finish();
  }
  ASSERT_EQ(received.size(), 20u);
  const auto job_now = get_job(*stub, job.job_id());
  ASSERT_TRUE(job_now);
  EXPECT_EQ(job_now->state(), v1::Job::RUNNING) << "the job ended before the drop; make it longer";
  std::this_thread::sleep_for(200ms);  // events go by while disconnected
  {
    v1::CancelJobRequest request;
    request.set_job_id(job.job_id());
    v1::Job cancelled;
    ASSERT_TRUE(stub->CancelJob(context().get(), request, &cancelled).ok());
  }
  const Watched rest = watch(*stub, job.job_id(), received.back().sequence() + 1);
  ASSERT_TRUE(rest.status.ok());
  received.insert(received.end(), rest.events.begin(), rest.events.end());
  const Watched reference = watch(*stub, job.job_id());
  ASSERT_TRUE(reference.status.ok()) << reference.status.error_message();
  EXPECT_TRUE(same_events(received, reference.events))
      << received.size() << " events vs " << reference.events.size();
  // from_sequence in the middle of the stored log starts exactly there.
  const Watched tail = watch(*stub, job.job_id(), 7);
  ASSERT_TRUE(tail.status.ok()) << tail.status.error_code() << " " << tail.status.error_message();
  ASSERT_FALSE(tail.events.empty());
  EXPECT_EQ(tail.events.front().sequence(), 7u);
  EXPECT_EQ(tail.events.size(), reference.events.size() - 6);
}

TEST(Watch, AWatcherThatReadsNothingHoldsUpNeitherTheJobNorOtherWatchers) {
  Daemon daemon;
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, long_scenario(2));
  // A stalled watcher: it opens the stream and never reads.
  v1::WatchJobRequest request;
  request.set_job_id(job.job_id());
  auto stalled_ctx = context();
  auto stalled = stub->WatchJob(stalled_ctx.get(), request);
  const Watched active = watch(*stub, job.job_id());
  ASSERT_TRUE(active.status.ok());
  ASSERT_TRUE(active.events.back().has_outcome());
  EXPECT_EQ(active.events.back().outcome().state(), v1::Job::SUCCEEDED);
  // The stalled one still gets everything once it reads.
  std::vector<v1::JobEvent> late;
  v1::JobEvent e;
  while (stalled->Read(&e)) late.push_back(e);
  EXPECT_TRUE(stalled->Finish().ok());
  EXPECT_TRUE(same_events(late, active.events));
}

TEST(Watch, AWatcherOfAQueuedJobFollowsItThroughToTheEnd) {
  Daemon daemon({"--concurrency", "1"});
  auto stub = daemon.stub();
  const v1::Job first = submit(*stub, long_scenario(1));
  const v1::Job second = submit(*stub, small_scenario());
  const Watched w = watch(*stub, second.job_id());
  ASSERT_TRUE(w.status.ok());
  ASSERT_GE(w.events.size(), 3u);
  EXPECT_EQ(w.events.front().state_change().state(), v1::Job::QUEUED);
  EXPECT_EQ(w.events.back().outcome().state(), v1::Job::SUCCEEDED);
  const auto done_first = get_job(*stub, first.job_id());
  ASSERT_TRUE(done_first);
  EXPECT_EQ(done_first->state(), v1::Job::SUCCEEDED);  // it ran first
}

// Deleting a job ends its watchers with a final event, whatever its state:
// a running one (stopped by the delete) and a queued one behind it.
TEST(Watch, DeletingAJobEndsEveryWatcherWithItsOutcome) {
  Daemon daemon({"--concurrency", "1"});
  auto stub = daemon.stub();
  const v1::Job running = submit(*stub, long_scenario(30));
  const v1::Job queued = submit(*stub, small_scenario());
  wait_for_state(*stub, running.job_id(), v1::Job::RUNNING);
  std::vector<std::thread> watchers;
  Watched of_running, of_queued;
  watchers.emplace_back([&] { of_running = watch(*stub, running.job_id()); });
  watchers.emplace_back([&] { of_queued = watch(*stub, queued.job_id()); });
  wait_for_step(*stub, running.job_id(), 1);
  for (const v1::Job& job : {queued, running}) {
    v1::DeleteJobRequest request;
    request.set_job_id(job.job_id());
    v1::DeleteJobResponse response;
    ASSERT_TRUE(stub->DeleteJob(context().get(), request, &response).ok());
  }
  for (std::thread& t : watchers) t.join();  // each watch has the harness's deadline
  for (const Watched* w : {&of_running, &of_queued}) {
    EXPECT_TRUE(w->status.ok()) << w->status.error_message();
    ASSERT_FALSE(w->events.empty());
    ASSERT_TRUE(w->events.back().has_outcome());
    EXPECT_EQ(w->events.back().outcome().state(), v1::Job::CANCELLED);
  }
}

}  // namespace
}  // namespace ldem::testing
