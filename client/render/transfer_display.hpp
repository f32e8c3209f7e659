// SPDX-License-Identifier: Apache-2.0
// A download's progress: a live line with bytes, percentage, rate and ETA on
// a terminal; plain timestamped lines (at most one per 2 s) otherwise.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace ldem::cli {

class TransferDisplay {
 public:
  TransferDisplay(std::FILE* out, bool quiet, std::string what);
  /// `done` of `total` bytes are in the file, `fresh` of them from this run.
  void update(std::uint64_t done, std::uint64_t total, std::uint64_t fresh);
  /// Ends the live line.
  void finish();

 private:
  std::FILE* out_;
  bool quiet_;
  bool terminal_;
  std::string what_;
  double start_;
  double last_plain_ = -1e300;
  bool line_open_ = false;
};

}  // namespace ldem::cli
