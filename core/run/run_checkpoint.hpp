// SPDX-License-Identifier: Apache-2.0
// A whole run's checkpoint (docs/checkpoints.md): the scenario's identity, the
// solver state, every recorder, and the snapshots already in the result file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>

#include "common/status.hpp"
#include "io/result_writer.hpp"
#include "recorders/recorder.hpp"
#include "solver/simulation.hpp"

namespace ldem {

/// Writes a checkpoint of `sim` between steps (after commit_step()) to `path`,
/// atomically. `recorders` in the order run() makes them; `writer` may be null
/// (then no snapshots are stored). Returns the checkpoint's size in bytes, or
/// kUnavailable naming the file and the OS reason.
Result<std::uint64_t> save_run_checkpoint(const std::filesystem::path& path, const Simulation& sim,
                                          std::span<const Recorder* const> recorders,
                                          const ResultWriter* writer);

/// Restores a run from the checkpoint at `path` into a freshly made `sim` and
/// `recorders` (as save_run_checkpoint's), and appends the stored snapshots to
/// `writer` (may be null). Errors: those of CheckpointReader::open,
/// check_identity's kFailedPrecondition (CHECKPOINT_MISMATCH) for a checkpoint
/// of another scenario, and kDataLoss (CHECKPOINT_CORRUPT) for missing or
/// malformed contents; on error `sim` and `recorders` must be discarded.
Status resume_run(const std::filesystem::path& path, Simulation& sim,
                  std::span<Recorder* const> recorders, ResultWriter* writer);

}  // namespace ldem
