// SPDX-License-Identifier: Apache-2.0
#include "slurm_executor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <string.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <thread>

#include "command.hpp"
#include "common/atomic_file.hpp"
#include "framing.hpp"

namespace ldem::server {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How often an idle spool is read again (as for a local worker).
constexpr auto kSpoolPoll = std::chrono::milliseconds(20);

// sbatch runs a script, not a program: this one runs the worker command it
// is given as arguments, so that no path is ever quoted into shell text.
constexpr const char* kBatchScript =
    "#!/bin/sh\n"
    "# Written by ldemd (executor \"slurm\"): runs the worker command sbatch passes.\n"
    "exec \"$@\"\n";

Status start_failed(const std::string& why) {
  return Status(StatusCode::kInternal, "cannot start a Slurm worker: " + why,
                "WORKER_START_FAILED");
}

// "sbatch: error: ..." trimmed to its first lines, for messages.
std::string first_lines(const std::string& text) {
  std::string shown = text.substr(0, 512);
  while (!shown.empty() && (shown.back() == '\n' || shown.back() == ' ')) shown.pop_back();
  return shown;
}

class SlurmWorker final : public Worker {
 public:
  SlurmWorker(SlurmExecutor& executor, std::string job_id, std::uint64_t slurm_job_id, int spool_fd,
              std::uint64_t offset, bool adopted, bool ended)
      : executor_(executor),
        job_id_(std::move(job_id)),
        slurm_job_id_(slurm_job_id),
        spool_fd_(spool_fd),
        reader_(spool_fd, offset),
        adopted_(adopted),
        alive_at_start_(!ended),
        ended_(ended) {
    executor_.follow(slurm_job_id_);
  }
  ~SlurmWorker() override {
    if (!detached_ && !ended_ && !outcome_) executor_.cancel(slurm_job_id_, false);
    executor_.unfollow(slurm_job_id_);
    ::close(spool_fd_);
  }

  Status send_start(const v1::WorkerStart& start) override {
    // The start file first: a released job that found none would fail.
    if (Status written = write_file_atomically(executor_.job_paths().worker_start(job_id_),
                                               start.SerializeAsString());
        !written.ok()) {
      executor_.cancel(slurm_job_id_, false);
      return start_failed(written.message());
    }
    if (Status released = executor_.release(slurm_job_id_); !released.ok()) {
      executor_.cancel(slurm_job_id_, false);  // held forever otherwise; it ends as a crash
      return released;
    }
    return {};
  }
  v1::WorkerRecord record() const override {
    v1::WorkerRecord r;
    r.set_slurm_job_id(slurm_job_id_);
    r.set_events_offset(events_read());
    return r;
  }
  std::uint64_t events_read() const override { return reader_.consumed(); }
  std::string name() const override { return "Slurm job " + std::to_string(slurm_job_id_); }
  bool alive_at_start() const override { return alive_at_start_; }
  bool adopted() const override { return adopted_; }
  bool from_this_boot() const override { return true; }  // a node's reboot is Slurm's NODE_FAIL

  std::optional<v1::WorkerEvent> next_event() override {
    v1::WorkerEvent event;
    auto checked_at = Clock::now();
    std::optional<Clock::time_point> ended_at;
    for (;;) {
      // The outcome is the worker's last message.
      if (detached_ || outcome_) return std::nullopt;
      const auto read = reader_.read_available(event);
      if (read == MessageReader::Result::Message) {
        if (event.has_outcome()) outcome_ = event.outcome().state();
        return event;
      }
      if (read != MessageReader::Result::NotYet || ended_) return std::nullopt;
      std::this_thread::sleep_for(kSpoolPoll);
      const auto now = Clock::now();
      if (now - checked_at < executor_.poll_interval()) continue;
      checked_at = now;
      if (ended_at) {
        // One more poll interval read after Slurm said it ended: a shared
        // file system may show the last bytes a little after the node wrote
        // them.
        ended_ = true;
      } else if (executor_.presence(slurm_job_id_) == SlurmExecutor::Presence::Ended) {
        ended_at = now;
      }
    }
  }
  bool has_event_ready() const override { return reader_.has_buffered_message(); }
  void signal(int signal) override {
    if (ended_) return;
    executor_.cancel(slurm_job_id_, signal != SIGKILL);
  }
  void detach() override { detached_ = true; }
  bool detached() const override { return detached_; }
  WorkerExit wait() override {
    // A worker that reported anything but a cancel ended as it said; a
    // cancel may have come from outside (scancel), which Slurm tells.
    if (outcome_ && *outcome_ != v1::Job::CANCELLED) return {};
    while (!ended_ && executor_.presence(slurm_job_id_) != SlurmExecutor::Presence::Ended) {
      std::this_thread::sleep_for(executor_.poll_interval());
    }
    ended_ = true;
    WorkerExit exit = executor_.end_of(slurm_job_id_);
    exit.stderr_tail = last_lines(executor_.job_paths().worker_log(job_id_));
    return exit;
  }

 private:
  SlurmExecutor& executor_;
  const std::string job_id_;
  const std::uint64_t slurm_job_id_;
  const int spool_fd_;
  MessageReader reader_;
  const bool adopted_, alive_at_start_;
  std::atomic<bool> ended_;  // Slurm has ended the job and its spool is read
  std::atomic<bool> detached_{false};
  std::optional<v1::Job::State> outcome_;  // the outcome read from the spool
};

}  // namespace

JobPaths SlurmExecutor::paths(const v1::DaemonConfig& config) {
  const fs::path shared = config.slurm().shared_dir();
  return {shared / "results", shared / "checkpoints"};
}

SlurmExecutor::SlurmExecutor(const v1::DaemonConfig& config, fs::path ldemd)
    : settings_(config.slurm()),
      ldemd_(std::move(ldemd)),
      batch_script_(fs::path(config.slurm().shared_dir()) / "ldem-worker.sbatch"),
      threads_(config.worker_threads()),
      memory_limit_bytes_(config.worker_memory_limit_bytes()),
      paths_(paths(config)),
      poll_interval_(config.slurm().poll_interval_seconds()) {}

Result<std::unique_ptr<SlurmExecutor>> SlurmExecutor::create(const v1::DaemonConfig& config,
                                                             fs::path ldemd) {
  const fs::path ldemd_on_nodes =
      config.slurm().ldemd_path().empty() ? ldemd : fs::path(config.slurm().ldemd_path());
  std::unique_ptr<SlurmExecutor> executor(new SlurmExecutor(config, ldemd_on_nodes));
  std::error_code ec;
  for (const fs::path& dir : {executor->paths_.results, executor->paths_.checkpoints}) {
    fs::create_directories(dir, ec);
    if (ec) {
      return Status(StatusCode::kUnavailable,
                    "slurm.shared_dir: cannot create " + dir.string() + ": " + ec.message(),
                    "SLURM_UNAVAILABLE");
    }
  }
  if (Status written = write_file_atomically(executor->batch_script_, kBatchScript);
      !written.ok()) {
    return Status(StatusCode::kUnavailable, "slurm.shared_dir: " + written.message(),
                  "SLURM_UNAVAILABLE");
  }
  fs::permissions(executor->batch_script_,
                  fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec, ec);
  auto version = run_command({"sbatch", "--version"});
  if (!version.ok() || version->exit_code != 0) {
    return Status(StatusCode::kUnavailable,
                  "executor: \"slurm\" needs sbatch in PATH: " +
                      (version.ok() ? first_lines(version->err) : version.status().message()),
                  "SLURM_UNAVAILABLE");
  }
  spdlog::info("executor slurm: {}, jobs in {}, nodes run {}", first_lines(version->out),
               config.slurm().shared_dir(), ldemd_on_nodes.string());
  return executor;
}

Result<std::unique_ptr<Worker>> SlurmExecutor::launch(const std::string& job_id) {
  const fs::path spool = paths_.events_spool(job_id);
  const int spool_fd = ::open(spool.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (spool_fd < 0) return start_failed("creating " + spool.string() + ": " + strerror(errno));
  std::error_code ignored;
  fs::remove(paths_.worker_start(job_id), ignored);
  SbatchRequest request;
  request.job_id = job_id;
  request.batch_script = batch_script_;
  request.worker_argv = {ldemd_.string(), "worker",
                         "--start-file",  paths_.worker_start(job_id).string(),
                         "--events-file", spool.string()};
  request.output = paths_.worker_log(job_id);
  request.working_directory = paths_.checkpoints;
  request.partition = settings_.partition();
  request.account = settings_.account();
  request.cpus_per_task = threads_;
  request.memory_bytes = memory_limit_bytes_;
  request.extra_args.assign(settings_.sbatch_extra_args().begin(),
                            settings_.sbatch_extra_args().end());
  const std::vector<std::string> argv = sbatch_arguments(request);
  auto submitted = run_command(argv);
  if (!submitted.ok() || submitted->exit_code != 0) {
    ::close(spool_fd);
    return start_failed(submitted.ok() ? command_line(argv) + ": " + first_lines(submitted->err)
                                       : submitted.status().message());
  }
  auto id = parse_sbatch_job_id(submitted->out);
  if (!id.ok()) {
    ::close(spool_fd);
    return id.status();
  }
  return std::unique_ptr<Worker>(
      new SlurmWorker(*this, job_id, id.value(), spool_fd, 0, false, false));
}

Result<std::unique_ptr<Worker>> SlurmExecutor::adopt(const std::string& job_id,
                                                     const v1::WorkerRecord& record) {
  const std::uint64_t id = record.slurm_job_id();
  if (id == 0) {
    return Status(StatusCode::kNotFound,
                  "the job's worker record names no Slurm job (it ran under executor \"local\")",
                  "WORKER_NOT_ADOPTABLE");
  }
  const fs::path spool = paths_.events_spool(job_id);
  const int spool_fd = ::open(spool.c_str(), O_RDONLY | O_CLOEXEC);
  if (spool_fd < 0 || ::lseek(spool_fd, off_t(record.events_offset()), SEEK_SET) < 0) {
    const std::string why = strerror(errno);
    if (spool_fd >= 0) ::close(spool_fd);
    cancel(id, false);  // nobody could follow it: the job's next attempt is the only writer
    return Status(StatusCode::kNotFound,
                  "the worker's event spool " + spool.string() + ": " + why + "; Slurm job " +
                      std::to_string(id) + " was cancelled",
                  "WORKER_SPOOL_MISSING");
  }
  // The previous daemon died before it wrote the start file: the job is
  // still held and never ran.
  bool ended = false;
  if (!fs::exists(paths_.worker_start(job_id))) {
    cancel(id, false);
    ended = true;
  } else {
    follow(id);
    ended = presence(id) == Presence::Ended;
    unfollow(id);
  }
  return std::unique_ptr<Worker>(
      new SlurmWorker(*this, job_id, id, spool_fd, record.events_offset(), true, ended));
}

SlurmExecutor::Presence SlurmExecutor::presence(std::uint64_t slurm_job_id) {
  std::lock_guard lock(mutex_);
  const auto now = Clock::now();
  if (!polled_at_ || now - *polled_at_ >= poll_interval_) {
    std::string ids;
    for (const std::uint64_t id : followed_) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    if (ids.empty()) ids = std::to_string(slurm_job_id);
    auto listed = run_command({"squeue", "-h", "-t", "all", "-j", ids, "-o", "%i %T"});
    polled_at_ = now;
    // squeue fails "Invalid job id specified" when none of the jobs is known.
    const bool none_known = listed.ok() && listed->exit_code != 0 &&
                            listed->err.find("Invalid job id") != std::string::npos;
    if (listed.ok() && (listed->exit_code == 0 || none_known)) {
      states_ = parse_squeue_states(listed->out);
      if (last_poll_failed_) spdlog::info("squeue answers again");
      last_poll_failed_ = false;
    } else {
      if (!last_poll_failed_) {
        spdlog::warn("squeue failed (jobs are taken as still running until it answers): {}",
                     listed.ok() ? first_lines(listed->err) : listed.status().message());
      }
      last_poll_failed_ = true;
    }
  }
  if (last_poll_failed_) return Presence::Unknown;
  const auto it = states_.find(slurm_job_id);
  return it != states_.end() && slurm_state_is_active(it->second) ? Presence::Active
                                                                  : Presence::Ended;
}

void SlurmExecutor::follow(std::uint64_t slurm_job_id) {
  std::lock_guard lock(mutex_);
  followed_.insert(slurm_job_id);
  polled_at_.reset();  // a new job is in no earlier answer
}

void SlurmExecutor::unfollow(std::uint64_t slurm_job_id) {
  std::lock_guard lock(mutex_);
  followed_.erase(slurm_job_id);
}

void SlurmExecutor::cancel(std::uint64_t slurm_job_id, bool graceful) {
  const std::string id = std::to_string(slurm_job_id);
  // Detached: slurmctld may be slow or down, and the caller holds the
  // scheduler's lock. The thread touches nothing of the executor.
  std::thread([id, graceful] {
    std::vector<std::string> kill = {"scancel", id};
    if (graceful) {
      // The worker is the batch step itself (the script execs it). A job
      // not yet running cannot take the signal: it is removed instead.
      auto signalled = run_command({"scancel", "--batch", "--signal=TERM", id});
      if (signalled.ok() && signalled->exit_code == 0) return;
    }
    auto killed = run_command(kill);
    if (!killed.ok() || killed->exit_code != 0) {
      spdlog::warn("{} failed: {}", command_line(kill),
                   killed.ok() ? first_lines(killed->err) : killed.status().message());
    }
  }).detach();
}

Status SlurmExecutor::release(std::uint64_t slurm_job_id) {
  const std::vector<std::string> argv = {"scontrol", "release", std::to_string(slurm_job_id)};
  auto released = run_command(argv);
  if (!released.ok()) return start_failed(released.status().message());
  if (released->exit_code != 0) {
    return start_failed(command_line(argv) + ": " + first_lines(released->err));
  }
  return {};
}

WorkerExit SlurmExecutor::end_of(std::uint64_t slurm_job_id) {
  const std::string id = std::to_string(slurm_job_id);
  auto shown = run_command({"scontrol", "show", "job", "-o", id});
  if (shown.ok() && shown->exit_code == 0) {
    if (auto end = parse_scontrol_job(shown->out)) return slurm_worker_exit(slurm_job_id, end);
  }
  // Past MinJobAge only accounting (slurmdbd) still knows the job.
  auto accounted =
      run_command({"sacct", "-n", "-X", "-P", "-o", "State,ExitCode,Reason", "-j", id});
  if (accounted.ok() && accounted->exit_code == 0) {
    return slurm_worker_exit(slurm_job_id, parse_sacct_job(accounted->out));
  }
  return slurm_worker_exit(slurm_job_id, std::nullopt);
}

}  // namespace ldem::server
