// SPDX-License-Identifier: Apache-2.0
// A job's events as `watch` shows them: the progress bar (or plain
// timestamped lines), state changes, warnings, checkpoints and the outcome;
// under -o json, each event as one line of JSON on stdout instead.
#pragma once

#include <cstdio>
#include <string>

#include "remote/job_follower.hpp"
#include "render/progress_display.hpp"

namespace ldem::cli {

class JobEventDisplay final : public JobEventSink {
 public:
  /// People's output goes to `out` (stderr); JSON lines to stdout.
  JobEventDisplay(std::string job_id, std::FILE* out, bool quiet, bool json);

  void on_event(const v1::JobEvent& event) override;
  void on_connection_lost(const RemoteError& why) override;
  void on_reconnected(std::uint64_t from_sequence) override;
  /// Ends the live line.
  void finish() { progress_.finish(); }

 private:
  std::string job_id_;
  bool quiet_;
  bool json_;
  bool reported_loss_ = false;
  ProgressDisplay progress_;
};

}  // namespace ldem::cli
