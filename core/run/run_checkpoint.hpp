// SPDX-License-Identifier: Apache-2.0
// A whole run's checkpoint (docs/checkpoints.md): the scenario's identity, the
// solver state and every recorder in one file, and the snapshots already in
// the result file in an archive beside it, one file per snapshot, each
// written once: a checkpoint costs the state, not the snapshots so far.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "common/sha256.hpp"
#include "common/status.hpp"
#include "io/result_writer.hpp"
#include "recorders/recorder.hpp"
#include "solver/simulation.hpp"

namespace ldem {

/// The directory beside a checkpoint that holds its snapshots:
/// `<checkpoint>.snapshots/`, one checkpoint file `<index>.ckpt` each.
std::filesystem::path snapshot_archive_of(const std::filesystem::path& checkpoint);

/// Removes a run's checkpoint, the `.partial` a killed writer may have left
/// beside it and its snapshot archive; what does not exist is skipped and
/// errors are ignored (for whoever discards a run's checkpoints).
void remove_run_checkpoint(const std::filesystem::path& checkpoint);

/// The checkpoints of one run. It remembers which snapshots are already in
/// the archive, so each is read back from the result file and written once.
/// Not thread-safe.
class RunCheckpoints {
 public:
  /// Checkpoints go to `path` (written atomically).
  explicit RunCheckpoints(std::filesystem::path path);

  /// Writes a checkpoint of `sim` between steps (after commit_step()):
  /// first the snapshots of `writer` not yet archived, then the checkpoint,
  /// which names each archived snapshot by its SHA-256. `recorders` in the
  /// order run() makes them; `writer` may be null (then no snapshots are
  /// stored). Returns the bytes written, or kUnavailable naming the file and
  /// the OS reason.
  Result<std::uint64_t> save(const Simulation& sim, std::span<const Recorder* const> recorders,
                             const ResultWriter* writer);

  /// Restores a run from the checkpoint at `from` into a freshly made `sim`
  /// and `recorders` (as save()'s), and appends the archived snapshots to
  /// `writer` (may be null). Errors: those of CheckpointReader::open,
  /// kFailedPrecondition (CHECKPOINT_MISMATCH) for a checkpoint of another
  /// scenario, and kDataLoss (CHECKPOINT_CORRUPT) for missing or malformed
  /// contents, snapshot files included; on error `sim` and `recorders` must
  /// be discarded. A later save() to the same path archives only the
  /// snapshots taken after it.
  Status resume(const std::filesystem::path& from, Simulation& sim,
                std::span<Recorder* const> recorders, ResultWriter* writer);

 private:
  std::filesystem::path path_;
  std::filesystem::path archive_;       // the directory archived_ describes; empty: none yet
  std::vector<Sha256Digest> archived_;  // archived_[i]: the body SHA-256 of snapshot i's file
};

}  // namespace ldem
