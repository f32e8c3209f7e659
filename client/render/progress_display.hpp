// SPDX-License-Identifier: Apache-2.0
// Shows a run's progress: a live bar with ETA and the latest energy balance
// on a terminal, plain timestamped lines otherwise.
#pragma once

#include <cstdio>
#include <mutex>

#include "run/run.hpp"

namespace ldem::cli {

class ProgressDisplay final : public RunObserver {
 public:
  ProgressDisplay(std::FILE* out, bool quiet);
  void on_progress(const Progress& progress) override;
  void on_energy(const EnergySample& sample) override;
  void on_warning(std::string_view warning) override;
  /// Ends the live line so that later output starts on a fresh line.
  void finish();

 private:
  std::FILE* out_;
  bool quiet_;
  bool terminal_;
  bool line_open_ = false;
  double last_plain_time_ = -1e300;
  EnergySample energy_;
};

}  // namespace ldem::cli
