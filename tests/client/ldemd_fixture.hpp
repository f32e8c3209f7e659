// SPDX-License-Identifier: Apache-2.0
// A real ldemd (LDEMD_PATH) on a loopback port in a temporary data
// directory, and ldemctl (LDEMCTL_PATH) pointed at it: the remote CLI tests'
// fixture. The port is chosen once per daemon object, so that a restarted
// daemon comes back at the same address.
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace ldem::testing {

namespace fs = std::filesystem;

/// A free loopback TCP port (bound once and released).
inline int free_loopback_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address);
  socklen_t length = sizeof address;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

inline bool port_accepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return ok;
}

/// Parses one JSON document (protobuf's JSON parser into a Value); a test
/// failure when it is not JSON.
inline google::protobuf::Value parse_json(const std::string& text) {
  google::protobuf::Value value;
  const auto status = google::protobuf::util::JsonStringToMessage(text, &value);
  EXPECT_TRUE(status.ok()) << "not JSON: " << status.ToString() << "\n" << text;
  return value;
}

/// The field `key` of a JSON object (a null Value when absent).
inline const google::protobuf::Value& field(const google::protobuf::Value& object,
                                            const std::string& key) {
  static const google::protobuf::Value kNull;
  const auto& fields = object.struct_value().fields();
  const auto it = fields.find(key);
  return it == fields.end() ? kNull : it->second;
}

/// The lines of `text`, without empty ones.
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    if (end > begin) lines.push_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return lines;
}

struct Captured {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

/// Runs a shell command line, capturing stdout and stderr apart.
inline Captured run_shell(const std::string& command, const fs::path& scratch) {
  const fs::path out = scratch / "cmd.out";
  const fs::path err = scratch / "cmd.err";
  const std::string line = command + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(line.c_str());
  Captured c;
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream o(out), e(err);
  c.out.assign(std::istreambuf_iterator<char>(o), {});
  c.err.assign(std::istreambuf_iterator<char>(e), {});
  return c;
}

class Ldemd {
 public:
  Ldemd(fs::path data_dir, std::vector<std::string> extra_flags = {})
      : data_dir_(std::move(data_dir)),
        port_(free_loopback_port()),
        flags_(std::move(extra_flags)) {}
  ~Ldemd() {
    stop();
    kill_workers();
  }

  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  const fs::path& data_dir() const { return data_dir_; }
  fs::path log_path() const { return data_dir_.string() + ".log"; }
  pid_t pid() const { return pid_; }

  /// Starts the daemon and waits until it accepts connections.
  bool start() {
    fs::create_directories(data_dir_);
    pid_ = ::fork();
    if (pid_ == 0) {
      const int log = ::open(log_path().c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      ::dup2(log, 1);
      ::dup2(log, 2);
      std::vector<std::string> args = {LDEMD_PATH,   "--listen",         address(),
                                       "--data-dir", data_dir_.string(), "--worker-threads",
                                       "1"};
      args.insert(args.end(), flags_.begin(), flags_.end());
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(LDEMD_PATH, argv.data());
      ::_exit(127);
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (std::chrono::steady_clock::now() < deadline) {
      if (port_accepts(port_)) return true;
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  /// SIGTERM (graceful) or SIGKILL, then waits for the process.
  void stop(int signal = SIGTERM) {
    if (pid_ <= 0) return;
    ::kill(pid_, signal);
    int status = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    pid_ = -1;
  }

  /// Workers outlive their daemon (the next one re-adopts them): those whose
  /// event spool, fd 4, lies in this data directory are killed.
  void kill_workers() const {
    const std::string prefix = fs::weakly_canonical(data_dir_).string() + "/";
    for (const auto& entry : fs::directory_iterator("/proc")) {
      const std::string name = entry.path().filename();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      std::error_code ec;
      const fs::path spool = fs::read_symlink(entry.path() / "fd" / "4", ec);
      if (!ec && spool.string().rfind(prefix, 0) == 0) ::kill(pid_t(std::stol(name)), SIGKILL);
    }
  }

  std::string log() const {
    std::ifstream in(log_path());
    return {std::istreambuf_iterator<char>(in), {}};
  }

 private:
  fs::path data_dir_;
  int port_;
  std::vector<std::string> flags_;
  pid_t pid_ = -1;
};

/// A scratch directory per test, with HOME and XDG_CONFIG_HOME pointing into
/// it so that no user's ~/.config/ldem/config or LDEM_* variable leaks in.
class RemoteCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ldemctl_remote_" + std::to_string(::getpid()) + "_" +
                                        info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "home");
    ::setenv("HOME", (dir_ / "home").c_str(), 1);
    ::setenv("XDG_CONFIG_HOME", (dir_ / "home" / ".config").c_str(), 1);
    ::unsetenv("LDEM_SERVER");
    ::unsetenv("LDEM_TOKEN");
  }
  void TearDown() override {
    daemon_.reset();
    if (!HasFailure()) fs::remove_all(dir_);
  }

  Ldemd& start_daemon(std::vector<std::string> flags = {}) {
    daemon_ = std::make_unique<Ldemd>(dir_ / "data", std::move(flags));
    EXPECT_TRUE(daemon_->start()) << daemon_->log();
    return *daemon_;
  }

  /// `ldemctl --server <daemon> ARGS`.
  Captured ldemctl(const std::string& args) {
    const std::string server = daemon_ ? "--server " + daemon_->address() + " " : "";
    return run_shell(std::string(LDEMCTL_PATH) + " " + server + args, dir_);
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

  static std::string small_scenario() {
    std::ifstream in(std::string(LDEM_TEST_DATA_DIR) + "/small_valid.textproto");
    return {std::istreambuf_iterator<char>(in), {}};
  }

  /// The small scenario run for `end_time` seconds of simulated time, with
  /// no snapshots: a job that takes a while.
  fs::path long_scenario(double end_time, const std::string& name = "long.textproto") {
    std::string text = small_scenario();
    text.replace(text.find("end_time: 0.05"), 14, "end_time: " + std::to_string(end_time));
    text.replace(text.find("snapshot_times: 0.04"), 20, "");
    text.replace(text.find("snapshot_times: 0.02"), 20, "");
    return write(name, text);
  }

  fs::path dir_;
  std::unique_ptr<Ldemd> daemon_;
};

}  // namespace ldem::testing
