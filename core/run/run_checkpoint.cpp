// SPDX-License-Identifier: Apache-2.0
#include "run/run_checkpoint.hpp"

#include "io/checkpoint.hpp"
#include "recorders/snapshot_recorder.hpp"

namespace ldem {

Result<std::uint64_t> save_run_checkpoint(const std::filesystem::path& path, const Simulation& sim,
                                          std::span<const Recorder* const> recorders,
                                          const ResultWriter* writer) {
  auto created = CheckpointWriter::create(path);
  if (!created.ok()) return created.status();
  CheckpointWriter& out = created.value();
  write_identity(out, CheckpointIdentity::of(sim.model()));
  write_state(out, sim);
  for (const Recorder* r : recorders) r->save(out);
  const std::uint64_t snapshots = writer ? writer->snapshot_count() : 0;
  out.put_scalar("snapshots/count", snapshots);
  for (std::uint64_t i = 0; i < snapshots; ++i) {
    // One snapshot in memory at a time.
    Result<Snapshot> snapshot = writer->read_snapshot(i);
    if (!snapshot.ok()) return snapshot.status();
    write_snapshot(out, i, snapshot.value());
  }
  const std::uint64_t bytes = out.bytes_written();
  Status finished = out.finish();
  if (!finished.ok()) return finished;
  return bytes;
}

Status resume_run(const std::filesystem::path& path, Simulation& sim,
                  std::span<Recorder* const> recorders, ResultWriter* writer) {
  auto opened = CheckpointReader::open(path);
  if (!opened.ok()) return opened.status();
  CheckpointReader& in = opened.value();
  Status identity = check_identity(in, CheckpointIdentity::of(sim.model()));
  if (!identity.ok()) return identity;
  read_state(in, sim);
  for (Recorder* r : recorders) r->restore(in);
  const auto snapshots = in.read_scalar<std::uint64_t>("snapshots/count");
  if (!in.status().ok()) return in.status();
  if (writer == nullptr) return {};
  for (const Recorder* r : recorders) {
    const auto* recorder = dynamic_cast<const SnapshotRecorder*>(r);
    if (recorder != nullptr && recorder->taken() != snapshots) {
      return Status(StatusCode::kFailedPrecondition,
                    "checkpoint " + path.string() + " holds " + std::to_string(snapshots) +
                        " of the " + std::to_string(recorder->taken()) +
                        " snapshots taken (it was written by a run without a result file)",
                    "CHECKPOINT_MISMATCH");
    }
  }
  if (writer->snapshot_count() != 0) {
    return Status(StatusCode::kFailedPrecondition,
                  "resume_run: the result file already holds snapshots");
  }
  for (std::uint64_t i = 0; i < snapshots; ++i) {
    const Snapshot snapshot = read_snapshot(in, i);
    if (!in.status().ok()) return in.status();
    Status written = writer->write_snapshot(snapshot);
    if (!written.ok()) return written;
  }
  return {};
}

}  // namespace ldem
