// SPDX-License-Identifier: Apache-2.0
#include "event_log.hpp"

#include <algorithm>

#include "proto_convert.hpp"

namespace ldem::server {

EventLog::Tail& EventLog::tail_locked(const std::string& job_id) {
  auto it = tails_.find(job_id);
  if (it == tails_.end()) {
    it = tails_.emplace(job_id, Tail{}).first;
    it->second.next_sequence = store_.last_sequence(job_id) + 1;
  }
  return it->second;
}

void EventLog::wake_all(std::vector<std::weak_ptr<LogWaiter>>& waiters) {
  for (auto& weak : waiters) {
    if (auto waiter = weak.lock()) waiter->wake();
  }
  waiters.clear();
}

Result<std::vector<v1::JobEvent>> EventLog::publish(const std::string& job_id,
                                                    std::vector<v1::JobEvent> events,
                                                    const v1::Job* job) {
  std::lock_guard publishing(publish_mutex_);
  std::uint64_t next;
  {
    std::lock_guard lock(mutex_);
    next = tail_locked(job_id).next_sequence;
  }
  const auto now = now_timestamp();
  bool closes = false;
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
    Tail& tail = tail_locked(job_id);
    tail.next_sequence = next;
    if (closes) {
      to_wake = std::move(tail.waiters);
      tails_.erase(job_id);
    } else {
      for (const v1::JobEvent& e : events) tail.recent.push_back(e);
      while (tail.recent.size() > memory_events_per_job_) tail.recent.pop_front();
      if (!events.empty()) to_wake = std::move(tail.waiters);
      tail.waiters.clear();
    }
  }
  wake_all(to_wake);
  return events;
}

std::vector<v1::JobEvent> EventLog::read(const std::string& job_id, std::uint64_t from,
                                         std::size_t limit) {
  {
    std::lock_guard lock(mutex_);
    auto it = tails_.find(job_id);
    if (it != tails_.end()) {
      const Tail& tail = it->second;
      if (from >= tail.next_sequence) return {};
      if (!tail.recent.empty() && from >= tail.recent.front().sequence()) {
        const std::size_t first = from - tail.recent.front().sequence();
        const std::size_t count = std::min(limit, tail.recent.size() - first);
        return {tail.recent.begin() + std::ptrdiff_t(first),
                tail.recent.begin() + std::ptrdiff_t(first + count)};
      }
    }
  }
  // Older than memory holds, or a job whose log is closed: every published
  // event is in the database.
  return store_.events(job_id, from, limit);
}

bool EventLog::wait(const std::string& job_id, std::uint64_t from,
                    std::weak_ptr<LogWaiter> waiter) {
  std::lock_guard lock(mutex_);
  Tail& tail = tail_locked(job_id);
  if (from < tail.next_sequence) return false;
  tail.waiters.push_back(std::move(waiter));
  return true;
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
