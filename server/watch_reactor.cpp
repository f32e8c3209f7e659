// SPDX-License-Identifier: Apache-2.0
// WatchJob: each watcher reads the job's event log from its own cursor, a
// batch at a time, and sleeps on the log when it has caught up. Nothing is
// queued per watcher beyond its batch, so any number of watchers cost the
// solver nothing and a slow one holds up no one.
#include <spdlog/spdlog.h>

#include <mutex>

#include "status_mapping.hpp"
#include "stream_reactors.hpp"

namespace ldem::server {
namespace {

constexpr std::size_t kBatch = 256;

bool is_terminal(v1::Job::State s) {
  return s == v1::Job::SUCCEEDED || s == v1::Job::FAILED || s == v1::Job::CANCELLED;
}

class WatchReactor final : public grpc::ServerWriteReactor<v1::JobEvent> {
 public:
  WatchReactor(EventLog& log, JobStore& store, std::string job_id, std::uint64_t from)
      : log_(log),
        store_(store),
        job_id_(std::move(job_id)),
        next_(std::max<std::uint64_t>(from, 1)),
        waker_(std::make_shared<Waker>(this)) {}

  void begin() {
    std::lock_guard lock(mutex_);
    advance();
  }

  void OnWriteDone(bool ok) override {
    std::lock_guard lock(mutex_);
    writing_ = false;
    if (!ok) {
      finish(grpc::Status(grpc::StatusCode::CANCELLED, "the watcher went away"));
      return;
    }
    advance();
  }

  void OnCancel() override {
    std::lock_guard lock(mutex_);
    cancelled_ = true;
    if (!writing_) finish(grpc::Status::CANCELLED);
  }

  void OnDone() override {
    waker_->detach();
    delete this;
  }

 private:
  // The log's handle on this reactor; detached before the reactor is deleted.
  class Waker final : public LogWaiter {
   public:
    explicit Waker(WatchReactor* reactor) : reactor_(reactor) {}
    void wake() override {
      std::lock_guard lock(mutex_);
      if (reactor_) reactor_->on_wake();
    }
    void detach() {
      std::lock_guard lock(mutex_);
      reactor_ = nullptr;
    }

   private:
    std::mutex mutex_;
    WatchReactor* reactor_;
  };

  void on_wake() {
    std::lock_guard lock(mutex_);
    if (!writing_) advance();
  }

  // mutex_ held. Starts the next write, finishes the stream, or waits on the
  // log. The stream ends OK only after the Outcome (or when it began past the
  // end of a finished job's log); anything it cannot read ends it with an
  // error status, so a client never takes a short stream for a whole one.
  void advance() {
    for (;;) {
      if (finished_) return;
      if (cancelled_) return finish(grpc::Status::CANCELLED);
      if (sent_outcome_) return finish(grpc::Status::OK);
      if (batch_.empty()) {
        auto read = log_.read(job_id_, next_, kBatch);
        if (!read.ok()) return fail(read.status());
        batch_ = std::move(read).value();
        batch_index_ = 0;
      }
      if (batch_index_ < batch_.size()) {
        current_ = std::move(batch_[batch_index_++]);
        if (batch_index_ == batch_.size()) batch_.clear();
        if (current_.sequence() != next_) {
          return fail(Status(StatusCode::kInternal,
                             "the log of job " + job_id_ + " skips from sequence " +
                                 std::to_string(next_) + " to " +
                                 std::to_string(current_.sequence()),
                             "EVENT_GAP"));
        }
        next_ = current_.sequence() + 1;
        sent_outcome_ = current_.has_outcome();
        writing_ = true;
        StartWrite(&current_);
        return;
      }
      auto job = store_.get(job_id_);
      if (!job.ok()) return fail(job.status());
      if (!job.value())
        return finish(grpc::Status(grpc::StatusCode::NOT_FOUND, "job " + job_id_ + " was deleted"));
      // A finished job's events are all in the database, committed with its
      // final state; the log's tail can lag that commit for a moment, so the
      // rest (the outcome at least) is read from the database.
      if (is_terminal(job.value()->state())) {
        auto rest = store_.events(job_id_, next_, kBatch);
        if (!rest.ok()) return fail(rest.status());
        if (!rest.value().empty()) {
          batch_ = std::move(rest).value();
          batch_index_ = 0;
          continue;
        }
        auto last = store_.last_sequence(job_id_);
        if (!last.ok()) return fail(last.status());
        if (next_ > last.value()) return finish(grpc::Status::OK);  // began past the end
        return fail(Status(StatusCode::kUnavailable,
                           "the log of job " + job_id_ + " read back short at sequence " +
                               std::to_string(next_) + "; reconnect from there",
                           "EVENT_LOG_SHORT"));
      }
      auto waiting = log_.wait(job_id_, next_, waker_);
      if (!waiting.ok()) return fail(waiting.status());
      if (waiting.value()) return;
    }
  }

  // Ends the stream with `why`, logged: a watcher that resumes from its last
  // sequence misses nothing.
  void fail(const Status& why) {
    spdlog::error("WatchJob {} ended at sequence {}: {}", job_id_, next_, why.to_string());
    finish(grpc::Status(to_grpc_code(why.code()), why.message()));
  }

  void finish(const grpc::Status& status) {
    if (finished_) return;
    finished_ = true;
    Finish(status);
  }

  EventLog& log_;
  JobStore& store_;
  const std::string job_id_;
  std::mutex mutex_;  // everything below
  std::uint64_t next_;
  std::vector<v1::JobEvent> batch_;
  std::size_t batch_index_ = 0;
  v1::JobEvent current_;  // the event being written
  bool writing_ = false, cancelled_ = false, finished_ = false, sent_outcome_ = false;
  std::shared_ptr<Waker> waker_;
};

}  // namespace

grpc::ServerWriteReactor<v1::JobEvent>* watch_job(EventLog& log, JobStore& store,
                                                  std::string job_id, std::uint64_t from_sequence) {
  auto* reactor = new WatchReactor(log, store, std::move(job_id), from_sequence);
  reactor->begin();
  return reactor;
}

}  // namespace ldem::server
