// SPDX-License-Identifier: Apache-2.0
// The HDF5 result file of one run (SPEC 5: a result file is visible only when
// complete). The layout is documented in docs/results.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>

#include "analysis/derived_products.hpp"
#include "common/status.hpp"
#include "lattice/lattice.hpp"
#include "model/model.hpp"
#include "recorders/records.hpp"

namespace ldem {

/// Writes one run's result file. The file is built under a temporary name
/// (`<final>.partial`) in the same directory, and only `finish()` makes it
/// visible under its final name (flush, fsync, rename, fsync of the directory).
/// A writer destroyed before finish() removes its temporary file.
///
/// Errors from HDF5 and the OS come back as Status (kUnavailable, naming the
/// path and the reason); HDF5's automatic error printing is turned off on the
/// calling thread. Records of the wrong shape give kInvalidArgument, calls after
/// finish() kFailedPrecondition. Not thread-safe: use one writer from one
/// thread at a time.
class ResultWriter {
 public:
  /// Creates `<final_path>.partial` (replacing a stale one) and writes the header
  /// parts at once: root attributes, /scenario, /model, /lattice and the empty
  /// extendible /snapshots datasets. `model` and `lattice` are read only during
  /// the call; nothing of them is kept. Fails with kUnavailable when the
  /// directory does not exist or is not writable, and kInvalidArgument when
  /// `model.cell_material` does not hold one entry per cell.
  static Result<std::unique_ptr<ResultWriter>> create(const std::filesystem::path& final_path,
                                                      const Model& model, const Lattice& lattice);

  ResultWriter(const ResultWriter&) = delete;
  ResultWriter& operator=(const ResultWriter&) = delete;
  /// Closes the file if still open and, unless finish() succeeded, removes the
  /// temporary file; the final path is never touched.
  ~ResultWriter();

  /// Appends one snapshot to /snapshots (any number, in the order given). Its
  /// arrays must hold 3 values per corner and per centre node of the lattice
  /// (kInvalidArgument otherwise, and nothing is appended).
  Status write_snapshot(const Snapshot& snapshot);

  /// Reads back snapshot `index` (< snapshot_count()) from the open file, for
  /// a checkpoint (a killed run loses the temporary file). kFailedPrecondition
  /// when the file is closed or the index is out of range.
  Result<Snapshot> read_snapshot(std::uint64_t index) const;

  /// Writes /energy, /probes, /lines, /damage, /run and /derived, closes and fsyncs the file,
  /// renames it to the final path (atomically replacing an existing file) and
  /// fsyncs the directory. kInvalidArgument (records of the wrong shape, probe
  /// or line names that are empty, contain '/' or repeat) writes nothing, and
  /// finish() may be called again. After any other error the file is closed,
  /// the temporary file stays until the writer is destroyed and the final path
  /// is untouched; the one exception is a failed fsync of the directory, which
  /// is reported after the rename. Once finish() succeeded it gives
  /// kFailedPrecondition.
  Status finish(const RunInfo& info, const RunRecords& records, const DerivedProducts& derived);

  /// The path the finished file will have.
  const std::filesystem::path& final_path() const { return final_path_; }
  /// The temporary path the file is built under: `<final_path>.partial`.
  const std::filesystem::path& partial_path() const { return partial_path_; }
  /// Snapshots appended so far.
  std::uint64_t snapshot_count() const { return snapshot_count_; }

 private:
  ResultWriter(std::filesystem::path final_path, std::filesystem::path partial_path,
               std::int64_t file, LatticeGrid grid);
  void close_file();

  std::filesystem::path final_path_;
  std::filesystem::path partial_path_;
  std::int64_t file_ = -1;  // hid_t of the open file; -1 once closed
  LatticeGrid grid_;
  std::uint64_t snapshot_count_ = 0;
  bool finished_ = false;
};

}  // namespace ldem
