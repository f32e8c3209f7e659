// SPDX-License-Identifier: Apache-2.0
// The one entry point every front end drives (the CLI's local run, the
// daemon's workers): a validated model in; progress, energies and a result
// file out; cancellable between steps.
#pragma once

#include <filesystem>
#include <stop_token>
#include <string_view>

#include "common/status.hpp"
#include "model/model.hpp"
#include "recorders/records.hpp"
#include "solver/prepare.hpp"

namespace ldem {

struct Progress {
  std::uint64_t step = 0, total_steps = 0;
  double time = 0, end_time = 0;  // s, simulated
  double fraction = 0;            // 0..1
  double steps_per_second = 0;
  double bar_updates_per_second = 0;
  double eta_seconds = 0;  // wall-clock estimate to the end
};

struct EnergySample {
  double time = 0;                                                                              // s
  double kinetic = 0, elastic = 0, damping = 0, absorbed = 0, external_work = 0, residual = 0;  // J
  double fracture = 0;  // J: dissipated by bar damage
};

/// Callbacks on the run thread, between steps, at most once per energy
/// sample or progress interval. They must not block.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_progress(const Progress& progress) { (void)progress; }
  virtual void on_energy(const EnergySample& sample) { (void)sample; }
  virtual void on_warning(std::string_view warning) { (void)warning; }
  /// A checkpoint of the state after `step` steps (simulated time `time`, s)
  /// is complete at `path`.
  virtual void on_checkpoint(std::uint64_t step, double time, const std::filesystem::path& path) {
    (void)step;
    (void)time;
    (void)path;
  }
};

/// Periodic checkpoints of a run (docs/checkpoints.md).
struct CheckpointOptions {
  std::filesystem::path path;   // written atomically (temp + fsync + rename); empty: no checkpoints
  double interval_seconds = 0;  // wall-clock seconds between checkpoints; <= 0: none
};

struct RunRequest {
  const Model* model = nullptr;  // lent; from validate()
  std::filesystem::path output;  // the result file; empty: keep results in memory only
  int threads = 0;               // 0: OpenMP's default
  double progress_interval_seconds = 0.5;
  CheckpointOptions checkpoint;
  /// A checkpoint of the same scenario to continue from; empty: start at t = 0.
  std::filesystem::path resume_from;
};

struct RunOutcome {
  RunInfo info;
  RunRecords records;                 // what the result file holds, for callers in-process
  std::filesystem::path result_path;  // empty when no file was asked for
};

/// Prepares the model (prepare(), whose problems it returns) and runs it to
/// its end time. The result file appears only complete;
/// on error or cancellation (kCancelled) nothing is left at `output`.
///
/// Checkpoints (docs/checkpoints.md): with `checkpoint.path` and a positive
/// interval, one is written atomically between steps whenever the interval has
/// passed (never after the last step), and once more when the run is
/// cancelled, so that a stop for a shutdown loses no work; on_checkpoint
/// follows each. A checkpoint that cannot be written fails the run
/// (kUnavailable). With `resume_from`, the run continues from that checkpoint
/// and writes a result file whose datasets are bitwise identical to an
/// uninterrupted run's; a missing checkpoint is kNotFound, a damaged one
/// kDataLoss (reason CHECKPOINT_CORRUPT), one of another scenario or format
/// kFailedPrecondition (CHECKPOINT_MISMATCH, CHECKPOINT_VERSION).
Result<RunOutcome> run(const RunRequest& request, RunObserver& observer, std::stop_token stop = {});

/// The same for a model prepared already (`prepared` from prepare(*request.model),
/// which the run takes): the front ends that show prepare()'s report first
/// build the lattice once.
Result<RunOutcome> run(const RunRequest& request, Prepared prepared, RunObserver& observer,
                       std::stop_token stop = {});

}  // namespace ldem
