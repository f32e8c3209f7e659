// SPDX-License-Identifier: Apache-2.0
// Each job's event log: every event is stored in the job database before any
// watcher can see it, and the latest ones are also kept in memory. Watchers
// do not get pushed copies: each reads the log at its own pace from its own
// cursor and asks to be woken when it has caught up, so a slow watcher costs
// the solver and the other watchers nothing, and one that fell behind reads
// the older events back from the database.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "job_store.hpp"

namespace ldem::server {

/// Something to wake when a job's log grows or is closed. wake() runs on the
/// publishing thread with no lock of the log held; it must not block.
class LogWaiter {
 public:
  virtual ~LogWaiter() = default;
  virtual void wake() = 0;
};

class EventLog {
 public:
  explicit EventLog(JobStore& store, std::size_t memory_events_per_job = 1024)
      : store_(store), memory_events_per_job_(memory_events_per_job) {}

  /// Appends `events` to the job's log (their sequence numbers are assigned
  /// here) and, when `job` is given, replaces the job's record, in one
  /// database transaction; then wakes the job's waiters. An event with an
  /// Outcome closes the log (its memory is released). Returns the events as
  /// stored.
  Result<std::vector<v1::JobEvent>> publish(const std::string& job_id,
                                            std::vector<v1::JobEvent> events,
                                            const v1::Job* job = nullptr);

  /// Up to `limit` events of the job with sequence >= `from`, in order; an
  /// error when the database cannot be read (never a short answer).
  Result<std::vector<v1::JobEvent>> read(const std::string& job_id, std::uint64_t from,
                                         std::size_t limit);

  /// Registers `waiter` to be woken once when the job has an event with
  /// sequence >= `from`, or when its log is closed or deleted. Returns false
  /// (and registers nothing) when there is nothing to wait for: such an event
  /// already exists, or the job has ended or is gone; read again.
  Result<bool> wait(const std::string& job_id, std::uint64_t from, std::weak_ptr<LogWaiter> waiter);

  /// Keeps the job's last events (up to the memory bound) for
  /// kRetiredSeconds, so that a watcher that was behind when the job is
  /// deleted still reads it through to its outcome. Call before the job's
  /// rows are removed.
  Status retire(const std::string& job_id);
  /// Wakes the job's waiters and forgets the job (it was deleted).
  void forget(const std::string& job_id);

  /// How long a deleted job's last events stay readable.
  static constexpr std::chrono::seconds kRetiredSeconds{60};

 private:
  // The in-memory end of a live job's log. A tail exists only for a job that
  // has not ended, and its next_sequence is never ahead of the database, so
  // "from >= next_sequence" truly means "nothing yet". Made by a publish or
  // by a waiter of a live job; dropped when the log is closed or deleted.
  struct Tail {
    std::uint64_t next_sequence = 1;
    std::deque<v1::JobEvent> recent;  // the latest events, contiguous, ending at next_sequence - 1
    std::vector<std::weak_ptr<LogWaiter>> waiters;
  };
  static void wake_all(std::vector<std::weak_ptr<LogWaiter>>& waiters);

  JobStore& store_;
  const std::size_t memory_events_per_job_;
  std::mutex publish_mutex_;  // one publisher at a time: sequences, then the database
  std::mutex mutex_;          // tails_
  std::map<std::string, Tail> tails_;
  // Deleted jobs' last events and when they were retired (see retire()).
  struct Retired {
    std::vector<v1::JobEvent> events;
    std::chrono::steady_clock::time_point at;
  };
  std::map<std::string, Retired> retired_;
};

}  // namespace ldem::server
