// SPDX-License-Identifier: Apache-2.0
// Shows a run's progress: a live bar with simulated time, percentage, rate,
// ETA and the latest energy balance on a terminal; plain timestamped lines
// otherwise. Drives both `ldemctl run` (as its RunObserver) and the remote
// `watch` (fed the daemon's events with their own times).
#pragma once

#include <cstdio>
#include <string>

#include "run/run.hpp"

namespace ldem::cli {

class ProgressDisplay final : public RunObserver {
 public:
  /// `terminal`: draw the live bar (default: whether `out` is a terminal).
  ProgressDisplay(std::FILE* out, bool quiet);
  ProgressDisplay(std::FILE* out, bool quiet, bool terminal);

  void on_progress(const Progress& progress) override;
  void on_energy(const EnergySample& sample) override;
  void on_warning(std::string_view warning) override;

  /// Progress that happened at `wall_time` (seconds since the epoch, UTC):
  /// plain lines carry that time, and come at most one per 2 s of it.
  void show(const Progress& progress, double wall_time);
  /// A line of its own (a state change, a reconnect) stamped `wall_time`.
  void note(const std::string& line, double wall_time);
  /// Ends the live line so that later output starts on a fresh line.
  void finish();
  bool terminal() const { return terminal_; }

 private:
  std::FILE* out_;
  bool quiet_;
  bool terminal_;
  bool line_open_ = false;
  double last_plain_time_ = -1e300;
  EnergySample energy_;
};

/// Seconds since the epoch, now.
double wall_clock_now();

/// "2026-12-14T04:12:59Z" for seconds since the epoch.
std::string utc_timestamp(double wall_time);

}  // namespace ldem::cli
