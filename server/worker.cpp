// SPDX-License-Identifier: Apache-2.0
#include "worker.hpp"

#include <string.h>

#include <fstream>
#include <vector>

namespace ldem::server {

std::string WorkerExit::describe() const {
  if (!how.empty()) return how;
  if (!status_known) return "ended (its exit status is unknown: a previous daemon started it)";
  if (signal != 0) {
    return "killed by signal " + std::to_string(signal) + " (" + ::strsignal(signal) + ")";
  }
  return "exited with code " + std::to_string(exit_code);
}

std::string last_lines(const std::filesystem::path& path) {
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

}  // namespace ldem::server
