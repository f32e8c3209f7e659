// SPDX-License-Identifier: Apache-2.0
#include "worker_process.hpp"

#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <fstream>
#include <vector>

extern char** environ;

namespace ldem::server {

namespace {

// The last non-empty lines of a file, at most about 1 KiB.
std::string read_tail(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line, tail;
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(line);
  }
  for (auto it = lines.rbegin(); it != lines.rend() && tail.size() < 1024; ++it) {
    tail = *it + (tail.empty() ? "" : "; ") + tail;
  }
  return tail;
}

}  // namespace

std::string WorkerExit::describe() const {
  if (signal != 0) {
    return "killed by signal " + std::to_string(signal) + " (" + ::strsignal(signal) + ")";
  }
  return "exited with code " + std::to_string(exit_code);
}

Result<std::unique_ptr<WorkerProcess>> WorkerProcess::spawn(
    const std::filesystem::path& binary, const v1::WorkerStart& start,
    std::uint64_t memory_limit_bytes, const std::filesystem::path& stderr_path) {
  auto error = [](const std::string& what) {
    return Status(StatusCode::kInternal, "cannot start a worker: " + what + ": " + strerror(errno),
                  "WORKER_START_FAILED");
  };
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) return error("socketpair");
  const int parent_fd = fds[0], child_fd = fds[1];

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, child_fd, 3);  // dup2 clears close-on-exec
  // What a dying worker says (libgomp, the C++ runtime) goes into its
  // failure reason.
  posix_spawn_file_actions_addopen(&actions, 2, stderr_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // Its own process group, so that a Ctrl-C meant for the daemon does not
  // kill the worker (the daemon re-queues it instead); default signal
  // handling and an empty mask, whatever the daemon's threads block.
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &all);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::string program = binary.string(), mode = "worker", flag = "--fd", fd_arg = "3";
  char* argv[] = {program.data(), mode.data(), flag.data(), fd_arg.data(), nullptr};
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, &attributes, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(child_fd);
  if (spawned != 0) {
    errno = spawned;
    ::close(parent_fd);
    return error(program);
  }
  std::unique_ptr<WorkerProcess> worker(new WorkerProcess(pid, parent_fd, stderr_path));
  // The limit is set before the worker gets its start message, so before it
  // allocates anything for the model.
  if (memory_limit_bytes > 0) {
    const rlimit limit{memory_limit_bytes, memory_limit_bytes};
    if (::prlimit(pid, RLIMIT_AS, &limit, nullptr) != 0) {
      worker->signal(SIGKILL);
      return error("setting the memory limit");
    }
  }
  if (!write_message(parent_fd, start)) {
    worker->signal(SIGKILL);
    return error("sending the job");
  }
  return worker;
}

WorkerProcess::~WorkerProcess() {
  signal(SIGKILL);
  wait();
  ::close(fd_);
}

std::optional<v1::WorkerEvent> WorkerProcess::next_event() {
  v1::WorkerEvent event;
  if (reader_.read(event) != MessageReader::Result::Message) return std::nullopt;
  return event;
}

bool WorkerProcess::has_event_ready() {
  if (reader_.has_buffered_message()) return true;
  pollfd p{fd_, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0;
}

void WorkerProcess::signal(int signal) {
  std::lock_guard lock(mutex_);
  if (!reaped_) ::kill(pid_, signal);
}

WorkerExit WorkerProcess::wait() {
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
  WorkerExit exit;
  if (r == pid_ && WIFSIGNALED(status)) exit.signal = WTERMSIG(status);
  if (r == pid_ && WIFEXITED(status)) exit.exit_code = WEXITSTATUS(status);
  exit.stderr_tail = read_tail(stderr_path_);
  return exit;
}

}  // namespace ldem::server
