// SPDX-License-Identifier: Apache-2.0
#include "event_log.hpp"

#include <algorithm>

#include "proto_convert.hpp"

namespace ldem::server {

void EventLog::wake_all(std::vector<std::weak_ptr<LogWaiter>>& waiters) {
  for (auto& weak : waiters) {
    if (auto waiter = weak.lock()) waiter->wake();
  }
  waiters.clear();
}

namespace {
bool is_terminal(v1::Job::State s) {
  return s == v1::Job::SUCCEEDED || s == v1::Job::FAILED || s == v1::Job::CANCELLED;
}
}  // namespace

Result<std::vector<v1::JobEvent>> EventLog::publish(const std::string& job_id,
                                                    std::vector<v1::JobEvent> events,
                                                    const v1::Job* job) {
  std::lock_guard publishing(publish_mutex_);
  std::uint64_t next = 0;
  {
    std::lock_guard lock(mutex_);
    if (auto it = tails_.find(job_id); it != tails_.end()) next = it->second.next_sequence;
  }
  if (next == 0) {  // no live tail: the database has the log's end
    auto last = store_.last_sequence(job_id);
    if (!last.ok()) return last.status();
    next = last.value() + 1;
  }
  const auto now = now_timestamp();
  bool closes = job && is_terminal(job->state());
  for (v1::JobEvent& e : events) {
    e.set_sequence(next++);
    if (!e.has_time()) *e.mutable_time() = now;
    closes = closes || e.has_outcome();
  }
  // Stored first: a watcher never sees an event that a crash could take back.
  Status stored = store_.commit(job_id, job, events);
  if (!stored.ok()) return stored;

  std::vector<std::weak_ptr<LogWaiter>> to_wake;
  {
    std::lock_guard lock(mutex_);
    if (closes) {
      if (auto it = tails_.find(job_id); it != tails_.end()) {
        to_wake = std::move(it->second.waiters);
        tails_.erase(it);
      }
    } else if (!events.empty()) {
      auto it = tails_.find(job_id);
      // A new tail only with the job's live record in hand: events alone
      // could belong to a job deleted meanwhile, whose tail no one would end.
      if (it == tails_.end() && job) it = tails_.emplace(job_id, Tail{}).first;
      if (it != tails_.end()) {
        Tail& tail = it->second;
        // A tail made by a waiter since this publish began may already count
        // these events (it read the database after the commit).
        for (const v1::JobEvent& e : events) {
          if (e.sequence() >= tail.next_sequence) tail.recent.push_back(e);
        }
        tail.next_sequence = std::max(tail.next_sequence, next);
        while (tail.recent.size() > memory_events_per_job_) tail.recent.pop_front();
        to_wake = std::move(tail.waiters);
        tail.waiters.clear();
      }
    }
  }
  wake_all(to_wake);
  return events;
}

Result<std::vector<v1::JobEvent>> EventLog::read(const std::string& job_id, std::uint64_t from,
                                                 std::size_t limit) {
  {
    std::lock_guard lock(mutex_);
    auto it = tails_.find(job_id);
    if (it != tails_.end()) {
      const Tail& tail = it->second;
      if (from >= tail.next_sequence) return std::vector<v1::JobEvent>{};
      if (!tail.recent.empty() && from >= tail.recent.front().sequence()) {
        const std::size_t first = from - tail.recent.front().sequence();
        const std::size_t count = std::min(limit, tail.recent.size() - first);
        return std::vector<v1::JobEvent>(tail.recent.begin() + std::ptrdiff_t(first),
                                         tail.recent.begin() + std::ptrdiff_t(first + count));
      }
    }
    const auto gone = retired_.find(job_id);
    if (gone != retired_.end() && !gone->second.events.empty() &&
        from >= gone->second.events.front().sequence()) {
      const std::vector<v1::JobEvent>& kept = gone->second.events;
      const std::size_t first = std::min<std::size_t>(from - kept.front().sequence(), kept.size());
      const std::size_t count = std::min(limit, kept.size() - first);
      return std::vector<v1::JobEvent>(kept.begin() + std::ptrdiff_t(first),
                                       kept.begin() + std::ptrdiff_t(first + count));
    }
  }
  // Older than memory holds, or a job whose log is closed: every published
  // event is in the database.
  return store_.events(job_id, from, limit);
}

Result<bool> EventLog::wait(const std::string& job_id, std::uint64_t from,
                            std::weak_ptr<LogWaiter> waiter) {
  std::lock_guard lock(mutex_);
  auto it = tails_.find(job_id);
  if (it == tails_.end()) {
    // No live tail: the job is queued (its first events came with the
    // insert), or it has ended or been deleted, which a tail made now would
    // outlive, never to be woken. Only a live job gets one; it starts at the
    // database's end, which the mutex keeps a publisher from passing by.
    auto job = store_.get(job_id);
    if (!job.ok()) return job.status();
    if (!job.value() || is_terminal(job.value()->state())) return false;
    auto last = store_.last_sequence(job_id);
    if (!last.ok()) return last.status();
    if (from <= last.value()) return false;
    it = tails_.emplace(job_id, Tail{}).first;
    it->second.next_sequence = last.value() + 1;
  }
  if (from < it->second.next_sequence) return false;
  it->second.waiters.push_back(std::move(waiter));
  return true;
}

Status EventLog::retire(const std::string& job_id) {
  auto last = store_.last_sequence(job_id);
  if (!last.ok()) return last.status();
  const std::uint64_t kept = memory_events_per_job_;
  const std::uint64_t from = last.value() > kept ? last.value() - kept + 1 : 1;
  auto events = store_.events(job_id, from, kept);
  if (!events.ok()) return events.status();
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  std::erase_if(retired_, [&](const auto& r) { return now - r.second.at > kRetiredSeconds; });
  retired_[job_id] = {std::move(events).value(), now};
  return {};
}

void EventLog::forget(const std::string& job_id) {
  std::vector<std::weak_ptr<LogWaiter>> to_wake;
  {
    std::lock_guard lock(mutex_);
    auto it = tails_.find(job_id);
    if (it == tails_.end()) return;
    to_wake = std::move(it->second.waiters);
    tails_.erase(it);
  }
  wake_all(to_wake);
}

}  // namespace ldem::server
