// SPDX-License-Identifier: Apache-2.0
#include "admission_pool.hpp"

#include <malloc.h>

#include <algorithm>

namespace ldem::server {
namespace {

// How often the watchdog looks for passed deadlines: a stop lands within it
// (plus one Lanczos step of the task).
constexpr auto kDeadlineTick = std::chrono::milliseconds(50);

}  // namespace

AdmissionPool::AdmissionPool(unsigned threads, std::size_t max_queued) : max_queued_(max_queued) {
  threads_.reserve(std::max(threads, 1u));
  for (unsigned i = 0; i < std::max(threads, 1u); ++i) threads_.emplace_back([this] { work(); });
  watchdog_ = std::jthread([this](std::stop_token stop) { watch_deadlines(stop); });
}

AdmissionPool::~AdmissionPool() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
    for (auto& [deadline, stop] : pending_) stop.request_stop();
  }
  ready_.notify_all();
  for (std::thread& t : threads_) t.join();
  watchdog_.request_stop();
}

bool AdmissionPool::submit(Task task, Clock::time_point deadline, std::stop_source stop) {
  {
    std::lock_guard lock(mutex_);
    if (closing_ || queue_.size() >= max_queued_) return false;
    pending_.emplace_back(deadline, stop);
    queue_.push_back({std::move(task), std::move(stop)});
  }
  ready_.notify_one();
  return true;
}

void AdmissionPool::work() {
  std::unique_lock lock(mutex_);
  while (true) {
    ready_.wait(lock, [this] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) return;  // closing, nothing left to answer
    Entry entry = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    entry.task(entry.stop.get_token());
    entry.task = nullptr;
    // A lattice of millions of nodes was just freed: give the pages back to
    // the system instead of keeping the peak for the daemon's lifetime.
    ::malloc_trim(0);
    lock.lock();
    pending_.remove_if([&](const auto& p) { return p.second == entry.stop; });
  }
}

void AdmissionPool::watch_deadlines(std::stop_token stop) {
  while (!stop.stop_requested()) {
    std::this_thread::sleep_for(kDeadlineTick);
    const Clock::time_point now = Clock::now();
    std::lock_guard lock(mutex_);
    for (auto& [deadline, source] : pending_) {
      if (now >= deadline) source.request_stop();
    }
  }
}

}  // namespace ldem::server
