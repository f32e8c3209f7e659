// SPDX-License-Identifier: Apache-2.0
#include "worker_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <vector>

extern char** environ;

namespace ldem::server {

namespace {

// How often an idle spool is looked at again: the latency of a worker's
// events, against wake-ups of an idle job.
constexpr int kSpoolPollMilliseconds = 20;

int open_pidfd(pid_t pid) { return int(::syscall(SYS_pidfd_open, pid, 0)); }

// This boot of the machine: a recorded pid means nothing after a reboot.
std::string boot_id() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id;
}

// The state letter and start time (clock ticks after boot) of a process, from
// /proc/<pid>/stat; none when there is no such process.
struct ProcessStat {
  char state = '?';
  std::uint64_t start_ticks = 0;
};
std::optional<ProcessStat> process_stat(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  const auto close = line.rfind(')');  // the command name may hold spaces and parentheses
  if (close == std::string::npos) return std::nullopt;
  std::istringstream rest(line.substr(close + 2));
  ProcessStat stat;
  rest >> stat.state;
  std::string skipped;
  for (int field = 4; field < 22; ++field) rest >> skipped;  // field 22 is starttime
  rest >> stat.start_ticks;
  if (!rest) return std::nullopt;
  return stat;
}

}  // namespace

Result<std::unique_ptr<WorkerProcess>> WorkerProcess::spawn(
    const std::filesystem::path& binary, std::uint64_t memory_limit_bytes,
    const std::filesystem::path& spool_path, const std::filesystem::path& stderr_path) {
  auto error = [](const std::string& what) {
    return Status(StatusCode::kInternal, "cannot start a worker: " + what + ": " + strerror(errno),
                  "WORKER_START_FAILED");
  };
  const int spool_fd = ::open(spool_path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  if (spool_fd < 0) return error("creating " + spool_path.string());
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) {
    ::close(spool_fd);
    return error("socketpair");
  }
  const int parent_fd = fds[0], child_fd = fds[1];

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, child_fd, 3);  // dup2 clears close-on-exec
  posix_spawn_file_actions_addopen(&actions, 4, spool_path.c_str(), O_WRONLY | O_APPEND, 0);
  // Nothing of the daemon's: its stdout may be a pipe that closes with it.
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  // What a dying worker says (libgomp, the C++ runtime) goes into its
  // failure reason.
  posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // A session of its own, so that neither a Ctrl-C meant for the daemon nor
  // the daemon's exit reaches the worker; default signal handling and an
  // empty mask, whatever the daemon's threads block.
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &all);
  posix_spawnattr_setflags(&attributes,
                           POSIX_SPAWN_SETSID | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::string program = binary.string(), mode = "worker", flag = "--fd", fd_arg = "3",
              events_flag = "--events-fd", events_arg = "4";
  char* argv[] = {program.data(),     mode.data(),       flag.data(), fd_arg.data(),
                  events_flag.data(), events_arg.data(), nullptr};
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, &attributes, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(child_fd);
  if (spawned != 0) {
    errno = spawned;
    ::close(parent_fd);
    ::close(spool_fd);
    return error(program);
  }
  const int pidfd = open_pidfd(pid);
  const int pidfd_errno = errno;
  std::unique_ptr<WorkerProcess> worker(
      new WorkerProcess(pid, pidfd, true, spool_fd, 0, stderr_path));
  worker->start_fd_ = parent_fd;
  worker->boot_id_ = boot_id();
  const auto stat = process_stat(pid);
  if (stat) worker->start_ticks_ = stat->start_ticks;
  // Without a pidfd (Linux >= 5.3) its end would go unnoticed, without its
  // start time a restarted daemon could not tell it from a successor.
  if (pidfd < 0 || !stat || worker->boot_id_.empty()) {
    errno = pidfd < 0 ? pidfd_errno : ENOENT;
    return error(pidfd < 0 ? "pidfd_open" : "reading /proc/<pid>/stat");  // killed with `worker`
  }
  // The limit is set before the worker gets its start message, so before it
  // allocates anything for the model.
  if (memory_limit_bytes > 0) {
    const rlimit limit{memory_limit_bytes, memory_limit_bytes};
    if (::prlimit(pid, RLIMIT_AS, &limit, nullptr) != 0) {
      const Status failed = error("setting the memory limit");
      worker->signal(SIGKILL);
      return failed;
    }
  }
  return worker;
}

Result<std::unique_ptr<WorkerProcess>> WorkerProcess::adopt(
    const v1::WorkerRecord& record, const std::filesystem::path& spool_path,
    const std::filesystem::path& stderr_path) {
  // The pidfd first, then the identity check: a process that ends after the
  // check leaves the pidfd on it, never on a successor with the same pid.
  const bool may_run = record.pid() > 0 && record.boot_id() == boot_id();
  int pidfd = may_run ? open_pidfd(record.pid()) : -1;
  if (may_run && pidfd < 0 && errno != ESRCH) {
    // It may be running, and it cannot be followed: not "ended".
    return Status(StatusCode::kInternal,
                  "cannot open a pidfd on worker pid " + std::to_string(record.pid()) + ": " +
                      strerror(errno),
                  "WORKER_NOT_ADOPTABLE");
  }
  const auto stat = pidfd >= 0 ? process_stat(record.pid()) : std::nullopt;
  if (pidfd >= 0 && (!stat || stat->state == 'Z' || stat->start_ticks != record.start_ticks())) {
    ::close(pidfd);
    pidfd = -1;
  }
  const int spool_fd = ::open(spool_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (spool_fd < 0 || ::lseek(spool_fd, off_t(record.events_offset()), SEEK_SET) < 0) {
    std::string why = "the worker's event spool " + spool_path.string() + ": " + strerror(errno);
    if (spool_fd >= 0) ::close(spool_fd);
    // Unreadable, the worker cannot be followed: it is stopped, so that the
    // job's next attempt is the only writer of its files.
    if (pidfd >= 0) {
      ::syscall(SYS_pidfd_send_signal, pidfd, SIGKILL, nullptr, 0);
      pollfd p{pidfd, POLLIN, 0};
      ::poll(&p, 1, 5000);
      ::close(pidfd);
      why += "; its worker (pid " + std::to_string(record.pid()) + ") was killed";
    }
    return Status(StatusCode::kNotFound, why, "WORKER_SPOOL_MISSING");
  }
  std::unique_ptr<WorkerProcess> worker(
      new WorkerProcess(record.pid(), pidfd, false, spool_fd, record.events_offset(), stderr_path));
  worker->boot_id_ = record.boot_id();
  worker->start_ticks_ = record.start_ticks();
  worker->ended_ = pidfd < 0;
  return worker;
}

bool WorkerProcess::from_this_boot() const { return boot_id_ == boot_id(); }

WorkerProcess::~WorkerProcess() {
  if (!detached_) {
    signal(SIGKILL);
    wait();
  }
  if (start_fd_ >= 0) ::close(start_fd_);
  if (pidfd_ >= 0) ::close(pidfd_);
  ::close(spool_fd_);
}

Status WorkerProcess::send_start(const v1::WorkerStart& start) {
  const bool sent = write_message(start_fd_, start);
  ::close(start_fd_);
  start_fd_ = -1;
  if (!sent) {
    return Status(StatusCode::kInternal,
                  std::string("cannot start a worker: sending the job: ") + strerror(errno),
                  "WORKER_START_FAILED");
  }
  return {};
}

v1::WorkerRecord WorkerProcess::record() const {
  v1::WorkerRecord r;
  r.set_pid(pid_);
  r.set_start_ticks(start_ticks_);
  r.set_boot_id(boot_id_);
  r.set_events_offset(events_read());
  return r;
}

std::optional<v1::WorkerEvent> WorkerProcess::next_event() {
  v1::WorkerEvent event;
  for (;;) {
    if (detached_) return std::nullopt;
    const auto read = reader_.read_available(event);
    if (read == MessageReader::Result::Message) return event;
    if (read != MessageReader::Result::NotYet || ended_) return std::nullopt;
    // Nothing new: wait a little, or until the process ends (then read what
    // it wrote last).
    pollfd p{pidfd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, kSpoolPollMilliseconds);
    if (ready > 0) ended_ = true;
  }
}

void WorkerProcess::signal(int signal) {
  std::lock_guard lock(mutex_);
  if (pidfd_ >= 0) {
    ::syscall(SYS_pidfd_send_signal, pidfd_, signal, nullptr, 0);
  } else if (child_ && !reaped_) {
    ::kill(pid_, signal);
  }
}

WorkerExit WorkerProcess::wait() {
  WorkerExit exit;
  if (!child_) {
    // Not ours to reap: the pidfd says when it ends, nothing says how.
    pollfd p{pidfd_, POLLIN, 0};
    while (pidfd_ >= 0 && ::poll(&p, 1, -1) < 0 && errno == EINTR) {
    }
    exit.status_known = false;
    exit.stderr_tail = last_lines(stderr_path_);
    return exit;
  }
  // Wait for the exit without reaping (the zombie keeps the pid), then reap
  // under the lock that signal() takes.
  siginfo_t info;
  while (::waitid(P_PID, id_t(pid_), &info, WEXITED | WNOWAIT) != 0 && errno == EINTR) {
  }
  std::lock_guard lock(mutex_);
  if (reaped_) return {};
  int status = 0;
  pid_t r;
  do {
    r = ::waitpid(pid_, &status, 0);
  } while (r < 0 && errno == EINTR);
  reaped_ = true;
  if (r == pid_ && WIFSIGNALED(status)) exit.signal = WTERMSIG(status);
  if (r == pid_ && WIFEXITED(status)) exit.exit_code = WEXITSTATUS(status);
  exit.stderr_tail = last_lines(stderr_path_);
  return exit;
}

}  // namespace ldem::server
