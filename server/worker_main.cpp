// SPDX-License-Identifier: Apache-2.0
#include "worker_main.hpp"

#include <omp.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <fcntl.h>
#include <string.h>

#include <fstream>
#include <new>
#include <sstream>
#include <stop_token>
#include <thread>

#include "framing.hpp"
#include "ldem/v1/worker.pb.h"
#include "model/validate.hpp"
#include "proto_convert.hpp"
#include "run/run.hpp"

namespace ldem::server {
namespace {

// Appends the run's callbacks to the event spool. A write that fails (the
// disk is full) stops the run: nobody would learn its outcome.
class SpoolObserver final : public RunObserver {
 public:
  SpoolObserver(int fd, std::stop_source& stop) : fd_(fd), stop_(stop) {}

  void on_progress(const Progress& progress) override {
    v1::WorkerEvent event;
    *event.mutable_progress() = to_proto(progress);
    send(event);
  }
  void on_energy(const EnergySample& sample) override {
    v1::WorkerEvent event;
    *event.mutable_energy() = to_proto(sample);
    send(event);
  }
  void on_warning(std::string_view warning) override {
    v1::WorkerEvent event;
    event.set_warning(std::string(warning));
    send(event);
  }
  void on_checkpoint(std::uint64_t step, double time, const std::filesystem::path& path) override {
    (void)path;  // the daemon knows where it asked for checkpoints
    v1::WorkerEvent event;
    event.mutable_checkpoint()->set_step(step);
    event.mutable_checkpoint()->set_time(time);
    send(event);
  }

 private:
  void send(const v1::WorkerEvent& event) {
    if (!write_message(fd_, event)) stop_.request_stop();
  }
  int fd_;
  std::stop_source& stop_;
};

v1::WorkerOutcome run_job(const v1::WorkerStart& start, int fd, std::stop_source& stop) {
  v1::WorkerOutcome outcome;
  // Before prepare(), which runs parallel loops too: under a memory limit
  // every OpenMP thread's stack counts.
  if (start.threads() > 0) omp_set_num_threads(int(start.threads()));
  Result<Model> model = validate(start.scenario());
  if (!model.ok()) {
    outcome.set_state(v1::Job::FAILED);
    *outcome.mutable_failure() = failure_from(model.status());
    return outcome;
  }
  RunRequest request;
  request.model = &model.value();
  request.output = start.result_path();
  request.threads = int(start.threads());
  request.progress_interval_seconds = start.progress_interval_seconds();
  request.checkpoint.path = start.checkpoint_path();
  request.checkpoint.interval_seconds = start.checkpoint_interval_seconds();
  request.resume_from = start.resume_from();
  SpoolObserver observer(fd, stop);
  Result<RunOutcome> ran = run(request, observer, stop.get_token());
  // A checkpoint this build cannot use (another ldem version wrote it, say)
  // costs the work it held, not the job.
  if (!ran.ok() && !request.resume_from.empty() &&
      ran.status().reason().rfind("CHECKPOINT_", 0) == 0) {
    observer.on_warning("the checkpoint cannot be used (" + ran.status().message() +
                        "): starting again from step 0");
    request.resume_from.clear();
    ran = run(request, observer, stop.get_token());
  }
  if (ran.ok()) {
    outcome.set_state(v1::Job::SUCCEEDED);
    outcome.set_wall_seconds(ran->info.wall_seconds);
    outcome.set_bar_updates_per_second(ran->info.bar_updates_per_second);
    outcome.set_max_relative_residual(ran->info.max_relative_residual);
  } else if (ran.status().code() == StatusCode::kCancelled) {
    outcome.set_state(v1::Job::CANCELLED);
  } else {
    outcome.set_state(v1::Job::FAILED);
    *outcome.mutable_failure() = failure_from(ran.status());
  }
  return outcome;
}

// SIGTERM is the cancel request: taken synchronously by one thread that asks
// the run to stop; the run checks between steps.
std::stop_source& stop_on_sigterm() {
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &term, nullptr);
  static std::stop_source stop;  // outlives the detached thread
  std::thread([term] {
    int signal = 0;
    if (sigwait(&term, &signal) == 0) stop.request_stop();
  }).detach();
  return stop;
}

int run_worker(const v1::WorkerStart& start, int events_fd, std::stop_source& stop) {
  spdlog::set_level(spdlog::level::warn);
  v1::WorkerEvent last;
  try {
    *last.mutable_outcome() = run_job(start, events_fd, stop);
  } catch (const std::bad_alloc&) {
    // Under the daemon's RLIMIT_AS an allocation that does not fit throws.
    rlimit limit{};
    ::getrlimit(RLIMIT_AS, &limit);
    const std::string limit_text = limit.rlim_cur == RLIM_INFINITY
                                       ? "this machine's memory"
                                       : std::to_string(limit.rlim_cur) + " bytes";
    last.mutable_outcome()->set_state(v1::Job::FAILED);
    *last.mutable_outcome()->mutable_failure() = make_failure(
        "OUT_OF_MEMORY", "out of memory: the run needs more than the worker's limit of " +
                             limit_text + " (`ldemctl validate` prints the estimate)");
  }
  return write_message(events_fd, last) ? 0 : 1;
}

}  // namespace

int worker_main(int start_fd, int events_fd) {
  // No parent-death signal: a worker outlives its daemon, whose successor
  // re-adopts it. A daemon that dies before sending the start message (it
  // sends it once the job's record names this process) ends it here.
  std::stop_source& stop = stop_on_sigterm();
  v1::WorkerStart start;
  MessageReader reader(start_fd);
  if (reader.read(start) != MessageReader::Result::Message) {
    spdlog::error("worker: no start message from the daemon");
    return 1;
  }
  ::close(start_fd);
  return run_worker(start, events_fd, stop);
}

int worker_main_from_files(const std::filesystem::path& start_file,
                           const std::filesystem::path& events_file) {
  std::stop_source& stop = stop_on_sigterm();
  std::ifstream in(start_file, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  v1::WorkerStart start;
  if (!in || !start.ParseFromString(bytes.str())) {
    spdlog::error("worker: --start-file {}: cannot read a start message from it",
                  start_file.string());
    return 1;
  }
  // Created (and truncated) by the daemon before it submitted this job.
  const int events_fd = ::open(events_file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (events_fd < 0) {
    spdlog::error("worker: --events-file {}: {}", events_file.string(), strerror(errno));
    return 1;
  }
  return run_worker(start, events_fd, stop);
}

}  // namespace ldem::server
