// SPDX-License-Identifier: Apache-2.0
// The event path under stress, seeded: many watchers with random
// from_sequence (before, inside and past the in-memory tail), random
// disconnects and reconnects, jobs that finish, are cancelled or deleted at
// random moments, submits writing to the database meanwhile, and a daemon
// restart (SIGTERM or SIGKILL) in the middle. After each trial every watch is
// compared with the job's stored log: a stream may end with an error (the
// watcher then resumes from its last sequence), never OK with events missing.
//
// LDEM_STRESS_SEED sets the seed (each trial prints its own), and
// LDEM_STRESS_SECONDS how long to keep starting trials (default 30; at least
// two trials run).
#include <algorithm>
#include <cstdio>
#include <iterator>
#include <map>
#include <mutex>

#include "daemon_harness.hpp"

namespace ldem::testing {
namespace {

std::uint64_t env_number(const char* name, std::uint64_t fallback) {
  const char* text = std::getenv(name);
  return text ? std::strtoull(text, nullptr, 10) : fallback;
}

bool is_terminal(v1::Job::State s) {
  return s == v1::Job::SUCCEEDED || s == v1::Job::FAILED || s == v1::Job::CANCELLED;
}

// The daemon and the channel to it, replaced when it restarts. Watchers take
// a stub per stream, so that after a restart they reach the new port.
class Endpoint {
 public:
  explicit Endpoint(Daemon& daemon) : daemon_(daemon), channel_(daemon.channel()) {}
  std::unique_ptr<v1::JobService::Stub> stub() {
    std::lock_guard lock(mutex_);
    return v1::JobService::NewStub(channel_);
  }
  void restart(int signal) {
    std::lock_guard lock(mutex_);
    daemon_.stop(signal);
    daemon_.start();
    channel_ = daemon_.channel();
  }

 private:
  std::mutex mutex_;
  Daemon& daemon_;
  std::shared_ptr<grpc::Channel> channel_;
};

// One watch of one job, followed across reconnects until its outcome, the
// job's deletion, or the end of its log.
struct Session {
  std::string job_id;
  std::uint64_t from = 1;  // the first sequence asked for
  std::vector<v1::JobEvent> events;
  bool outcome = false;
  bool not_found = false;       // the job was deleted
  bool ended_ok_early = false;  // OK without an outcome: only right past the log's end
  int streams = 0;              // streams opened (reconnects + 1)
  std::vector<std::string> problems;
};

Session follow(Endpoint& endpoint, const std::string& job_id, std::uint64_t from,
               std::mt19937_64& rng) {
  Session s;
  s.job_id = job_id;
  s.from = std::max<std::uint64_t>(from, 1);
  std::uint64_t next = s.from;
  const auto give_up = std::chrono::steady_clock::now() + scaled(std::chrono::seconds(120));
  while (std::chrono::steady_clock::now() < give_up) {
    ++s.streams;
    auto stub = endpoint.stub();
    auto ctx = context("", std::chrono::seconds(60));
    v1::WatchJobRequest request;
    request.set_job_id(job_id);
    request.set_from_sequence(next);
    auto reader = stub->WatchJob(ctx.get(), request);
    // Two streams in five are dropped by the client after a few events.
    const std::size_t drop_after = rng() % 5 < 2 ? 1 + rng() % 40 : SIZE_MAX;
    std::size_t read = 0;
    bool dropped = false;
    v1::JobEvent e;
    while (reader->Read(&e)) {
      if (dropped) continue;  // what was in flight when we hung up
      if (e.sequence() != next) {
        s.problems.push_back("stream " + std::to_string(s.streams) + " went from " +
                             std::to_string(next) + " to " + std::to_string(e.sequence()));
      }
      next = e.sequence() + 1;
      s.outcome = s.outcome || e.has_outcome();
      s.events.push_back(e);
      if (++read == drop_after) {
        ctx->TryCancel();
        dropped = true;
      }
    }
    const grpc::Status status = reader->Finish();
    if (s.outcome) {
      if (!status.ok() && !dropped) {
        s.problems.push_back("the stream that brought the outcome ended with " +
                             std::to_string(status.error_code()));
      }
      return s;
    }
    if (status.ok()) {
      if (dropped) continue;  // the stream had ended before the cancel took
      s.ended_ok_early = true;
      return s;
    }
    switch (status.error_code()) {
      case grpc::StatusCode::NOT_FOUND:
        s.not_found = true;
        return s;
      case grpc::StatusCode::CANCELLED:    // our drop, or the daemon shutting down
      case grpc::StatusCode::UNAVAILABLE:  // a restart, or a read the daemon could not do
      case grpc::StatusCode::DEADLINE_EXCEEDED:
        std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 50));
        continue;
      default:
        s.problems.push_back("stream " + std::to_string(s.streams) + " ended with " +
                             std::to_string(status.error_code()) + ": " + status.error_message());
        return s;
    }
  }
  s.problems.push_back("no outcome within the time limit");
  return s;
}

struct TrialCount {
  std::size_t sessions = 0, streams = 0, events = 0, jobs = 0, deleted = 0;
};

TrialCount run_trial(std::uint64_t seed) {
  SCOPED_TRACE("trial seed " + std::to_string(seed));
  std::mt19937_64 rng(seed);
  Daemon daemon({"--concurrency", "2", "--checkpoint-interval", "0.2"});
  Endpoint endpoint(daemon);

  std::mutex jobs_mutex;
  std::vector<std::string> jobs, deleted;
  auto add_job = [&](std::mt19937_64& r) {
    const double seconds = 0.3 + double(r() % 100) / 100.0;  // 0.3-1.3 s in a release build
    auto stub = endpoint.stub();
    const v1::Job job = submit(*stub, long_scenario(seconds));
    std::lock_guard lock(jobs_mutex);
    if (!job.job_id().empty()) jobs.push_back(job.job_id());
  };
  for (int i = 0; i < 5; ++i) add_job(rng);

  // Watchers: each follows a few jobs from random points.
  constexpr int kWatchers = 12;
  std::vector<std::vector<Session>> sessions(kWatchers);
  std::vector<std::thread> watchers;
  for (int w = 0; w < kWatchers; ++w) {
    watchers.emplace_back([&, w, watcher_seed = rng()] {
      std::mt19937_64 r(watcher_seed);
      for (int k = 0; k < 3; ++k) {
        std::string id;
        {
          std::lock_guard lock(jobs_mutex);
          id = jobs[r() % jobs.size()];
        }
        static constexpr std::uint64_t kFroms[] = {0, 1, 2, 7, 30, 120, 400, 5000};
        const std::uint64_t from = kFroms[r() % std::size(kFroms)];
        sessions[w].push_back(follow(endpoint, id, from, r));
        std::this_thread::sleep_for(std::chrono::milliseconds(r() % 100));
      }
    });
  }

  // Meanwhile: submits, a cancel, a delete, and one restart, in a random order.
  std::vector<int> actions = {0, 0, 1, 2, 3};
  std::shuffle(actions.begin(), actions.end(), rng);
  for (int action : actions) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100 + rng() % 400));
    std::string victim;
    {
      std::lock_guard lock(jobs_mutex);
      victim = jobs[rng() % jobs.size()];
    }
    if (action == 0) {
      add_job(rng);
    } else if (action == 1) {
      auto stub = endpoint.stub();
      v1::CancelJobRequest request;
      request.set_job_id(victim);
      v1::Job job;
      (void)stub->CancelJob(context().get(), request, &job);  // it may have ended already
    } else if (action == 2) {
      auto stub = endpoint.stub();
      v1::DeleteJobRequest request;
      request.set_job_id(victim);
      v1::DeleteJobResponse response;
      const grpc::Status status = stub->DeleteJob(context().get(), request, &response);
      std::lock_guard lock(jobs_mutex);
      if (status.ok()) deleted.push_back(victim);
    } else {
      endpoint.restart(rng() % 2 ? SIGKILL : SIGTERM);
    }
  }
  for (auto& t : watchers) t.join();

  // Every job that is left ends; its whole log is the reference.
  std::map<std::string, std::vector<v1::JobEvent>> logs;
  auto stub = endpoint.stub();
  for (const std::string& id : jobs) {
    if (std::find(deleted.begin(), deleted.end(), id) != deleted.end()) continue;
    const auto deadline = std::chrono::steady_clock::now() + scaled(std::chrono::seconds(120));
    std::optional<v1::Job> job;
    while (std::chrono::steady_clock::now() < deadline) {
      job = get_job(*stub, id);
      if (job && is_terminal(job->state())) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    EXPECT_TRUE(job && is_terminal(job->state())) << "job " << id << " did not end";
    const Watched all = watch(*stub, id);
    EXPECT_TRUE(all.status.ok()) << id << ": " << all.status.error_message();
    EXPECT_TRUE(!all.events.empty() && all.events.back().has_outcome()) << id;
    for (std::size_t k = 0; k < all.events.size(); ++k) {
      EXPECT_EQ(all.events[k].sequence(), k + 1) << id;
    }
    logs[id] = all.events;
  }

  TrialCount count;
  count.jobs = jobs.size();
  count.deleted = deleted.size();
  for (const auto& list : sessions) {
    for (const Session& s : list) {
      ++count.sessions;
      count.streams += std::size_t(s.streams);
      count.events += s.events.size();
      for (const std::string& p : s.problems) ADD_FAILURE() << "job " << s.job_id << ": " << p;
      const bool was_deleted = std::find(deleted.begin(), deleted.end(), s.job_id) != deleted.end();
      if (s.not_found) {
        EXPECT_TRUE(was_deleted) << "job " << s.job_id << " reported deleted but was not";
        continue;
      }
      if (was_deleted && !logs.count(s.job_id)) continue;  // followed to its end before the delete
      const auto& log = logs[s.job_id];
      if (s.ended_ok_early) {
        EXPECT_GT(s.from, log.size()) << "job " << s.job_id << ": a watch from " << s.from
                                      << " ended OK without the outcome, after " << s.events.size()
                                      << " of " << log.size() << " events";
        continue;
      }
      // From its first sequence to the outcome, exactly the stored log.
      const std::size_t expected = s.from <= log.size() ? log.size() - (s.from - 1) : 0;
      EXPECT_EQ(s.events.size(), expected)
          << "job " << s.job_id << " from " << s.from << " over " << s.streams << " streams";
      for (std::size_t k = 0; k < std::min(expected, s.events.size()); ++k) {
        if (s.events[k].SerializeAsString() != log[s.from - 1 + k].SerializeAsString()) {
          ADD_FAILURE() << "job " << s.job_id << ": event " << s.events[k].sequence()
                        << " differs from the stored one";
          break;
        }
      }
    }
  }
  return count;
}

TEST(EventStreamStress, EveryWatcherGetsEveryEventOrAnErrorThroughCancelsDeletesAndRestarts) {
  const std::uint64_t seed = env_number("LDEM_STRESS_SEED", 20261217);
  const auto budget = std::chrono::seconds(env_number("LDEM_STRESS_SECONDS", 30));
  std::mt19937_64 seeds(seed);
  const auto start = std::chrono::steady_clock::now();
  TrialCount total;
  int trials = 0;
  while (trials < 2 || std::chrono::steady_clock::now() - start < budget) {
    const std::uint64_t trial_seed = seeds();
    const TrialCount c = run_trial(trial_seed);
    ++trials;
    total.sessions += c.sessions;
    total.streams += c.streams;
    total.events += c.events;
    total.jobs += c.jobs;
    total.deleted += c.deleted;
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "trial " << trials << " (seed " << trial_seed << ") failed";
      break;
    }
  }
  std::printf(
      "event stream stress: seed %llu, %d trials, %zu jobs (%zu deleted), %zu watches over %zu "
      "streams, %zu events checked against the stored logs\n",
      static_cast<unsigned long long>(seed), trials, total.jobs, total.deleted, total.sessions,
      total.streams, total.events);
}

}  // namespace
}  // namespace ldem::testing
