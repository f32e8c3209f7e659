// SPDX-License-Identifier: Apache-2.0
// Test support for the server tests: a real ldemd on a loopback port in a
// temporary data directory, gRPC stubs to it, and small helpers (scenarios,
// watching, fetching, hashing).
#pragma once

#include <fcntl.h>
#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/sha256.hpp"
#include "io/scenario_file.hpp"
#include "ldem/v1/service.grpc.pb.h"

extern char** environ;

namespace ldem::testing {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// Under ThreadSanitizer the solver is several times slower: long jobs are
/// made shorter by this factor so that the tests take seconds there too.
#if defined(__SANITIZE_THREAD__)
inline constexpr double kSlowdown = 8;
inline constexpr bool kUnderTsan = true;
#else
inline constexpr double kSlowdown = 1;
inline constexpr bool kUnderTsan = false;
#endif
/// Sanitizers reserve terabytes of address space for their shadow memory,
/// so a worker under them cannot run with an RLIMIT_AS.
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderSanitizer = true;
#else
inline constexpr bool kUnderSanitizer = false;
#endif

/// How much slower than a quiet machine this run may be, for deadlines: the
/// load average per core (at least 1) when the deadline is set, doubled
/// under ThreadSanitizer, times LDEM_TEST_TIME_SCALE when that is set. A
/// loaded CI machine then gets longer deadlines instead of failed tests.
inline double time_scale() {
  double load = 0;
  std::ifstream("/proc/loadavg") >> load;
  const double cores = std::max(1u, std::thread::hardware_concurrency());
  double scale = std::max(1.0, load / cores) * (kUnderTsan ? 2 : 1);
  if (const char* env = std::getenv("LDEM_TEST_TIME_SCALE")) scale *= std::max(1.0, std::atof(env));
  return scale;
}

/// `d` on a quiet machine, scaled by time_scale().
template <typename Rep, typename Period>
std::chrono::milliseconds scaled(std::chrono::duration<Rep, Period> d) {
  return std::chrono::milliseconds(
      std::int64_t(std::chrono::duration<double, std::milli>(d).count() * time_scale()));
}

/// A fresh directory under the system's temp dir, removed at the end.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ =
        fs::temp_directory_path() / ("ldemd-test-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// The small scenario of tests/data (351 nodes, 1790 bars), with its end
/// time set to `end_time` seconds (0.05 s: 79 steps).
inline v1::Scenario small_scenario(double end_time = 0.05) {
  auto loaded = load_scenario(fs::path(LDEM_TEST_DATA_DIR) / "small_valid.textproto");
  EXPECT_TRUE(loaded.ok()) << loaded.status().to_string();
  v1::Scenario s = loaded.value();
  s.mutable_time()->set_end_time(end_time);
  return s;
}

/// A scenario that runs for some seconds in this build: tens of thousands of
/// steps (about 16 simulated seconds a second of a worker on this machine
/// class; 1.6 before the kernel of December 2026 was 2-6x faster on this tiny
/// lattice), with the probes thinned to every 8th step so that the result
/// file stays a few MB.
inline v1::Scenario long_scenario(double seconds_in_release = 4) {
  v1::Scenario s = small_scenario(seconds_in_release * 16 / kSlowdown);
  s.mutable_outputs()->set_probe_interval(0.005);
  return s;
}

/// The `ldemd worker` processes whose parent is `parent` (zombies too, so
/// that they can be reaped).
inline std::vector<pid_t> workers_of(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    std::ifstream cmdline(entry.path() / "cmdline");
    std::string program, mode;
    std::getline(cmdline, program, '\0');
    std::getline(cmdline, mode, '\0');
    if (mode == "worker") out.push_back(pid_t(std::stol(name)));
  }
  return out;
}

/// The workers whose daemon has gone and that this process took over as
/// their subreaper (see Daemon).
inline std::vector<pid_t> orphaned_workers() { return workers_of(getpid()); }

/// One ldemd process. Arguments beyond the defaults (a loopback port chosen
/// by the system, one solver thread per worker, frequent progress) are added
/// by the test; the data directory survives restarts of the same object.
/// Workers outlive their daemon: this process is their subreaper, so that a
/// restarted daemon finds them as a real one would, and the destructor ends
/// those still running.
class Daemon {
 public:
  explicit Daemon(std::vector<std::string> args = {}) : args_(std::move(args)) {
    prctl(PR_SET_CHILD_SUBREAPER, 1);
    start();
  }
  ~Daemon() {
    // A daemon that ended by itself (a crash, a sanitizer report) fails the
    // test with its log, so that the streams it cut short are explained.
    int status = 0;
    if (pid_ > 0 && waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      ADD_FAILURE() << "ldemd exited by itself ("
                    << (WIFEXITED(status) ? "code " + std::to_string(WEXITSTATUS(status))
                                          : "signal " + std::to_string(WTERMSIG(status)))
                    << "); its log:\n"
                    << log_text();
    }
    if (pid_ > 0) stop(SIGKILL);
    for (const pid_t worker : orphaned_workers()) {
      kill(worker, SIGKILL);
      waitpid(worker, nullptr, 0);
    }
  }

  /// Starts the daemon and waits until it listens. Fails the test if it does
  /// not within 30 s.
  void start() {
    // libgomp is not built with ThreadSanitizer either: the daemon's own
    // validation then runs single-threaded (workers get --worker-threads 1).
    if (kUnderTsan) setenv("OMP_NUM_THREADS", "1", 1);
    fs::remove(dir_.path() / "ldemd.port");
    std::vector<std::string> argv = {LDEMD_PATH, "--data-dir",          dir_.path().string(),
                                     "--listen", "127.0.0.1:0",         "--worker-threads",
                                     "1",        "--progress-interval", "0.05"};
    argv.insert(argv.end(), args_.begin(), args_.end());
    std::vector<char*> raw;
    for (auto& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string log = log_path().string();
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    ASSERT_EQ(posix_spawn(&pid_, raw[0], &actions, nullptr, raw.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    const auto deadline = std::chrono::steady_clock::now() + scaled(30s);
    while (!fs::exists(dir_.path() / "ldemd.port")) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        FAIL() << "ldemd exited at start; its log:\n" << log_text();
      }
      if (std::chrono::steady_clock::now() > deadline)
        FAIL() << "ldemd did not start:\n" << log_text();
      std::this_thread::sleep_for(20ms);
    }
    std::ifstream in(dir_.path() / "ldemd.port");
    in >> port_;
    channels_.clear();
  }

  /// Sends `signal` and reaps the daemon. Returns its exit code, or
  /// 128 + signal when a signal ended it.
  int stop(int signal = SIGTERM) {
    if (pid_ <= 0) return -1;
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  /// Sends `signal` and waits up to `timeout` (scaled) for the daemon to end:
  /// its exit code as stop() gives it, or none (and the daemon is killed)
  /// when it was still running.
  std::optional<int> stop_within(int signal, std::chrono::milliseconds timeout) {
    if (pid_ <= 0) return std::nullopt;
    kill(pid_, signal);
    const auto deadline = std::chrono::steady_clock::now() + scaled(timeout);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) != pid_) {
      if (std::chrono::steady_clock::now() > deadline) {
        stop(SIGKILL);
        return std::nullopt;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

  std::shared_ptr<grpc::Channel> channel() {
    if (channels_.empty()) {
      channels_.push_back(grpc::CreateChannel("127.0.0.1:" + std::to_string(port_),
                                              grpc::InsecureChannelCredentials()));
    }
    return channels_.front();
  }
  std::unique_ptr<v1::JobService::Stub> stub() { return v1::JobService::NewStub(channel()); }

  const fs::path& data_dir() const { return dir_.path(); }
  fs::path log_path() const { return dir_.path() / "ldemd.log"; }
  std::string log_text() const {
    std::ifstream in(log_path());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }

 private:
  TempDir dir_;
  std::vector<std::string> args_;
  pid_t pid_ = -1;
  int port_ = 0;
  std::vector<std::shared_ptr<grpc::Channel>> channels_;
};

/// A client context with `token` as bearer token (none when empty) and a
/// deadline (scaled by the machine's load), so that a hung daemon fails the
/// test instead of blocking it.
inline std::unique_ptr<grpc::ClientContext> context(const std::string& token = "",
                                                    std::chrono::seconds deadline = 120s) {
  auto c = std::make_unique<grpc::ClientContext>();
  c->set_deadline(std::chrono::system_clock::now() + scaled(deadline));
  if (!token.empty()) c->AddMetadata("authorization", "Bearer " + token);
  return c;
}

inline v1::Job submit(v1::JobService::Stub& stub, const v1::Scenario& scenario,
                      const std::string& token = "", int priority = 0) {
  v1::SubmitJobRequest request;
  *request.mutable_scenario() = scenario;
  request.set_priority(priority);
  v1::Job job;
  const grpc::Status status = stub.SubmitJob(context(token).get(), request, &job);
  EXPECT_TRUE(status.ok()) << status.error_message();
  return job;
}

inline std::optional<v1::Job> get_job(v1::JobService::Stub& stub, const std::string& id,
                                      const std::string& token = "") {
  v1::GetJobRequest request;
  request.set_job_id(id);
  v1::Job job;
  if (!stub.GetJob(context(token).get(), request, &job).ok()) return std::nullopt;
  return job;
}

/// Polls until the job is in `state` (or `timeout` passes); returns the job.
inline v1::Job wait_for_state(v1::JobService::Stub& stub, const std::string& id,
                              v1::Job::State state, std::chrono::seconds timeout = 120s,
                              const std::string& token = "") {
  if (id.empty()) {  // a submit that failed (and said so): nothing to wait for
    ADD_FAILURE() << "no job id to wait for " << v1::Job::State_Name(state);
    return v1::Job{};
  }
  const auto deadline = std::chrono::steady_clock::now() + scaled(timeout);
  std::optional<v1::Job> job;
  while (std::chrono::steady_clock::now() < deadline) {
    job = get_job(stub, id, token);
    if (job && job->state() == state) return *job;
    std::this_thread::sleep_for(20ms);
  }
  ADD_FAILURE() << "job " << id << " never reached " << v1::Job::State_Name(state)
                << (job ? ", it is " + v1::Job::State_Name(job->state()) : ", it is gone");
  return job.value_or(v1::Job{});
}

/// Polls until the running job has made progress past `step`.
inline void wait_for_step(v1::JobService::Stub& stub, const std::string& id, std::uint64_t step,
                          std::chrono::seconds timeout = 120s) {
  const auto deadline = std::chrono::steady_clock::now() + scaled(timeout);
  while (std::chrono::steady_clock::now() < deadline) {
    auto job = get_job(stub, id);
    if (job && job->progress().step() > step) return;
    std::this_thread::sleep_for(20ms);
  }
  ADD_FAILURE() << "job " << id << " did not pass step " << step;
}

/// Every event of a WatchJob stream from `from` until the stream ends, and
/// the stream's status: check it, since a stream cut short by an error holds
/// fewer events.
struct Watched {
  std::vector<v1::JobEvent> events;
  grpc::Status status;
};
inline Watched watch(v1::JobService::Stub& stub, const std::string& id, std::uint64_t from = 0,
                     const std::string& token = "") {
  v1::WatchJobRequest request;
  request.set_job_id(id);
  request.set_from_sequence(from);
  auto ctx = context(token);
  auto reader = stub.WatchJob(ctx.get(), request);
  Watched w;
  v1::JobEvent e;
  while (reader->Read(&e)) w.events.push_back(e);
  w.status = reader->Finish();
  return w;
}

/// The result's bytes from `offset`, and the status of the stream.
struct Fetched {
  std::string data;
  std::uint64_t total_size = 0;
  std::string sha256;
  grpc::Status status;
};
inline Fetched fetch(v1::JobService::Stub& stub, const std::string& id, std::uint64_t offset = 0,
                     const std::string& token = "") {
  v1::FetchResultRequest request;
  request.set_job_id(id);
  request.set_offset(offset);
  auto ctx = context(token);
  auto reader = stub.FetchResult(ctx.get(), request);
  Fetched f;
  v1::ResultChunk chunk;
  while (reader->Read(&chunk)) {
    EXPECT_EQ(chunk.offset(), offset + f.data.size());
    f.data += chunk.data();
    f.total_size = chunk.total_size();
    f.sha256 = chunk.sha256();
  }
  f.status = reader->Finish();
  return f;
}

inline std::string write_file(const fs::path& path, const std::string& data) {
  std::ofstream(path, std::ios::binary) << data;
  auto hash = sha256_of_file(path);
  return hash.ok() ? to_hex(hash.value()) : "";
}

/// tests/server/h5_same.py: exit 0 when two result files hold the same data.
inline const std::string kSame = std::string(LDEM_SOURCE_DIR) + "/tests/server/h5_same.py";

inline fs::path result_of(const Daemon& daemon, const std::string& job_id) {
  return daemon.data_dir() / "results" / (job_id + ".h5");
}

/// Waits until the job has written a checkpoint and run past it.
inline std::uint64_t wait_for_checkpoint(v1::JobService::Stub& stub, const std::string& id) {
  const auto deadline = std::chrono::steady_clock::now() + scaled(std::chrono::seconds(120));
  while (std::chrono::steady_clock::now() < deadline) {
    auto job = get_job(stub, id);
    if (job && job->checkpoint_step() > 0 && job->progress().step() > job->checkpoint_step()) {
      return job->checkpoint_step();
    }
    if (job && job->state() != v1::Job::QUEUED && job->state() != v1::Job::RUNNING) {
      ADD_FAILURE() << "job " << id << " ended (" << v1::Job::State_Name(job->state())
                    << ") before it wrote a checkpoint: its scenario is too short";
      return 0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "job " << id << " wrote no checkpoint";
  return 0;
}

/// The result of the same scenario run start to end without interruption.
inline fs::path uninterrupted_result(Daemon& daemon, const v1::Scenario& scenario) {
  auto stub = daemon.stub();
  const v1::Job job = submit(*stub, scenario);
  wait_for_state(*stub, job.job_id(), v1::Job::SUCCEEDED);
  return result_of(daemon, job.job_id());
}

/// Runs a shell command, returning its exit code.
inline int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The job, whose worker crashed once (its event says so, with `how`), was
/// re-queued, resumed from its checkpoint as attempt 2 and ended with the
/// result an uninterrupted run gives, bit for bit.
inline void expect_resumed_after_one_crash(Daemon& daemon, v1::JobService::Stub& stub,
                                           const std::string& job_id, const v1::Scenario& scenario,
                                           const std::string& how) {
  const v1::Job done = wait_for_state(stub, job_id, v1::Job::SUCCEEDED);
  EXPECT_EQ(done.worker_crashes(), 1u);
  EXPECT_EQ(done.attempt(), 2);
  const Watched w = watch(stub, job_id);
  ASSERT_TRUE(w.status.ok()) << w.status.error_code() << " " << w.status.error_message();
  bool requeued = false, resumed = false;
  for (const auto& e : w.events) {
    if (!e.has_state_change()) continue;
    const std::string& message = e.state_change().message();
    if (e.state_change().state() == v1::Job::QUEUED) {
      requeued = message.find("worker crash 1 of 3") != std::string::npos &&
                 message.find(how) != std::string::npos;
    }
    if (e.state_change().state() == v1::Job::RUNNING && e.attempt() == 2) {
      resumed = message.find("resuming from the checkpoint") != std::string::npos;
    }
  }
  EXPECT_TRUE(requeued) << "no re-queue that says \"" << how << "\"";
  EXPECT_TRUE(resumed);
  const fs::path reference = uninterrupted_result(daemon, scenario);
  EXPECT_EQ(shell(kSame + " " + result_of(daemon, job_id).string() + " " + reference.string()), 0);
}

/// The ErrorDetail reason in a failed call's trailers.
inline std::string error_reason(const grpc::ClientContext& ctx) {
  const auto& trailers = ctx.GetServerTrailingMetadata();
  const auto it = trailers.find("ldem-error-bin");
  if (it == trailers.end()) return "";
  v1::ErrorDetail detail;
  detail.ParseFromArray(it->second.data(), int(it->second.size()));
  return detail.reason();
}

/// A unary call of `method` with `wire` as the request's bytes, through a
/// generic stub: the status, the reply's bytes and the ErrorDetail reason of
/// the trailers.
struct RawReply {
  grpc::Status status;
  std::string bytes, reason;
};

inline RawReply raw_call(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                         const std::string& wire,
                         std::chrono::milliseconds deadline = std::chrono::seconds(10)) {
  grpc::GenericStub generic(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + scaled(deadline));
  grpc::Slice slice(wire);
  grpc::ByteBuffer request(&slice, 1), reply;
  std::mutex m;
  std::condition_variable cv;
  std::optional<grpc::Status> status;
  generic.UnaryCall(&ctx, method, grpc::StubOptions(), &request, &reply, [&](grpc::Status s) {
    std::lock_guard lock(m);
    status = s;
    cv.notify_one();
  });
  std::unique_lock lock(m);
  cv.wait(lock, [&] { return status.has_value(); });
  RawReply out{*status, "", error_reason(ctx)};
  std::vector<grpc::Slice> slices;
  if (status->ok() && reply.Dump(&slices).ok()) {
    for (const auto& s : slices)
      out.bytes.append(reinterpret_cast<const char*>(s.begin()), s.size());
  }
  return out;
}

/// grpc.health.v1.Health/Check for `service` ("" : the server): the status,
/// and the reply's bytes (`\x08\x01` is HealthCheckResponse{status: SERVING}).
inline std::pair<grpc::Status, std::string> health_check(
    const std::shared_ptr<grpc::Channel>& channel, const std::string& service = "",
    std::chrono::milliseconds deadline = std::chrono::seconds(10)) {
  // HealthCheckRequest{service}: field 1, length-delimited.
  std::string wire;
  if (!service.empty()) wire = std::string("\x0a", 1) + char(service.size()) + service;
  RawReply reply = raw_call(channel, "/grpc.health.v1.Health/Check", wire, deadline);
  return {reply.status, reply.bytes};
}

}  // namespace ldem::testing
