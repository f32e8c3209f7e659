// SPDX-License-Identifier: Apache-2.0
// The expensive part of admission (assembling a scenario's lattice and its
// stability estimate) off the gRPC serving threads: a fixed number of
// threads, a bounded queue, a deadline per task and a stop when its client
// leaves. The serving threads only queue, so health and every other call
// stay answered however large the scenarios being validated are.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <list>
#include <mutex>
#include <stop_token>
#include <thread>
#include <vector>

namespace ldem::server {

class AdmissionPool {
 public:
  using Clock = std::chrono::steady_clock;
  /// Runs a task; it must end soon after `stop` is requested.
  using Task = std::function<void(std::stop_token stop)>;

  AdmissionPool(unsigned threads, std::size_t max_queued);
  /// Requests a stop of every task, runs the queued ones (which see the stop
  /// at once, so each still answers its client) and joins the threads.
  ~AdmissionPool();
  AdmissionPool(const AdmissionPool&) = delete;
  AdmissionPool& operator=(const AdmissionPool&) = delete;

  /// Queues `task`, which runs exactly once; `stop` is requested when
  /// `deadline` passes (and by the caller, e.g. when the client cancels).
  /// False, and the task is not run, when `max_queued` tasks already wait.
  bool submit(Task task, Clock::time_point deadline, std::stop_source stop);

 private:
  struct Entry {
    Task task;
    std::stop_source stop;
  };
  void work();
  void watch_deadlines(std::stop_token stop);

  const std::size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Entry> queue_;
  // Deadlines of the tasks queued or running (both can be stopped).
  std::list<std::pair<Clock::time_point, std::stop_source>> pending_;
  bool closing_ = false;
  std::vector<std::thread> threads_;
  std::jthread watchdog_;
};

}  // namespace ldem::server
