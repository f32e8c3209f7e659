// SPDX-License-Identifier: Apache-2.0
#include "run/run_checkpoint.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>
#include <utility>

#include "common/checkpoint_file.hpp"
#include "lattice/lattice_grid.hpp"
#include "recorders/snapshot_recorder.hpp"
#include "solver/state_io.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

/// What a checkpoint belongs to. A run resumes only from a checkpoint whose
/// identity equals its own, field for field.
struct CheckpointIdentity {
  std::string scenario_name;
  std::string scenario_sha256;  // hex SHA-256 of Model::scenario_text (canonical text format)
  std::array<std::uint32_t, 3> cells{};
  std::uint64_t corner_slots = 0, centre_slots = 0;
  double dt = 0;  // s
  std::uint64_t steps = 0;
  std::string software_version;

  static CheckpointIdentity of(const Model& model);
};

CheckpointIdentity CheckpointIdentity::of(const Model& model) {
  CheckpointIdentity id;
  id.scenario_name = model.name;
  id.scenario_sha256 = to_hex(sha256(model.scenario_text));
  id.cells = {model.domain.nx, model.domain.ny, model.domain.nz};
  const LatticeGrid grid(model.domain.nx, model.domain.ny, model.domain.nz);
  id.corner_slots = grid.corner_slots();
  id.centre_slots = grid.centre_slots();
  id.dt = model.report.dt;
  id.steps = model.report.steps;
  id.software_version = LDEM_VERSION;
  return id;
}

void write_identity(CheckpointWriter& out, const CheckpointIdentity& id) {
  out.put_string("identity/scenario_name", id.scenario_name);
  out.put_string("identity/scenario_sha256", id.scenario_sha256);
  out.put("identity/cells", std::span<const std::uint32_t>(id.cells));
  out.put_scalar("identity/corner_slots", id.corner_slots);
  out.put_scalar("identity/centre_slots", id.centre_slots);
  out.put_scalar("identity/dt", id.dt);
  out.put_scalar("identity/steps", id.steps);
  out.put_string("identity/software_version", id.software_version);
}

/// kFailedPrecondition (reason CHECKPOINT_MISMATCH) naming the first field of
/// the stored identity that differs from `expected`, with both values.
Status check_identity(CheckpointReader& in, const CheckpointIdentity& expected) {
  CheckpointIdentity stored;
  stored.scenario_name = in.read_string("identity/scenario_name");
  stored.scenario_sha256 = in.read_string("identity/scenario_sha256");
  in.read("identity/cells", std::span<std::uint32_t>(stored.cells));
  stored.corner_slots = in.read_scalar<std::uint64_t>("identity/corner_slots");
  stored.centre_slots = in.read_scalar<std::uint64_t>("identity/centre_slots");
  stored.dt = in.read_scalar<double>("identity/dt");
  stored.steps = in.read_scalar<std::uint64_t>("identity/steps");
  stored.software_version = in.read_string("identity/software_version");
  if (!in.status().ok()) return in.status();

  auto mismatch = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
    return Status(StatusCode::kFailedPrecondition,
                  "checkpoint " + in.path().string() + " is of another run: " + what + " is " +
                      theirs + " in the checkpoint and " + ours + " in this run",
                  "CHECKPOINT_MISMATCH");
  };
  auto cells = [](const std::array<std::uint32_t, 3>& c) {
    return std::to_string(c[0]) + " x " + std::to_string(c[1]) + " x " + std::to_string(c[2]);
  };
  auto number = [](double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value);
    return std::string(text);
  };
  if (stored.scenario_name != expected.scenario_name) {
    return mismatch("the scenario name", "'" + stored.scenario_name + "'",
                    "'" + expected.scenario_name + "'");
  }
  if (stored.cells != expected.cells) {
    return mismatch("the lattice", cells(stored.cells) + " cells",
                    cells(expected.cells) + " cells");
  }
  if (stored.corner_slots != expected.corner_slots ||
      stored.centre_slots != expected.centre_slots) {
    return mismatch(
        "the slot count (corners, centres)",
        std::to_string(stored.corner_slots) + ", " + std::to_string(stored.centre_slots),
        std::to_string(expected.corner_slots) + ", " + std::to_string(expected.centre_slots));
  }
  if (stored.scenario_sha256 != expected.scenario_sha256) {
    return mismatch("the scenario text's SHA-256 (the scenario was changed)",
                    stored.scenario_sha256, expected.scenario_sha256);
  }
  if (stored.dt != expected.dt) {
    return mismatch("the time step dt (s)", number(stored.dt), number(expected.dt));
  }
  if (stored.steps != expected.steps) {
    return mismatch("the step count", std::to_string(stored.steps), std::to_string(expected.steps));
  }
  if (stored.software_version != expected.software_version) {
    return mismatch("the ldem version", stored.software_version, expected.software_version);
  }
  return {};
}

fs::path snapshot_file(const fs::path& archive, std::size_t index) {
  return archive / (std::to_string(index) + ".ckpt");
}

/// Writes one snapshot to its own file; its body's SHA-256, or kUnavailable.
Result<Sha256Digest> archive_snapshot(const fs::path& file, const Snapshot& snapshot) {
  auto created = CheckpointWriter::create(file);
  if (!created.ok()) return created.status();
  CheckpointWriter& out = created.value();
  out.put_scalar("snapshot/time", snapshot.time);
  out.put_scalar("snapshot/step", snapshot.step);
  out.put("snapshot/corner_displacement", snapshot.corner_displacement);
  out.put("snapshot/corner_velocity", snapshot.corner_velocity);
  out.put("snapshot/centre_displacement", snapshot.centre_displacement);
  out.put("snapshot/centre_velocity", snapshot.centre_velocity);
  LDEM_RETURN_IF_ERROR(out.finish());
  return out.body_sha256();
}

/// Reads back a snapshot file, which must be the one whose body has `digest`.
Result<Snapshot> read_archived_snapshot(const fs::path& file, const Sha256Digest& digest,
                                        const fs::path& checkpoint) {
  auto opened = CheckpointReader::open(file);
  if (!opened.ok()) {
    return Status(StatusCode::kDataLoss,
                  "checkpoint " + checkpoint.string() + ": its snapshot " + file.string() +
                      " cannot be used: " + opened.status().message(),
                  "CHECKPOINT_CORRUPT");
  }
  CheckpointReader& in = opened.value();
  if (in.body_sha256() != digest) {
    return Status(StatusCode::kDataLoss,
                  "checkpoint " + checkpoint.string() + ": its snapshot " + file.string() +
                      " has SHA-256 " + to_hex(in.body_sha256()) + ", the checkpoint says " +
                      to_hex(digest),
                  "CHECKPOINT_CORRUPT");
  }
  Snapshot snapshot;
  snapshot.time = in.read_scalar<double>("snapshot/time");
  snapshot.step = in.read_scalar<std::uint64_t>("snapshot/step");
  in.read("snapshot/corner_displacement", snapshot.corner_displacement);
  in.read("snapshot/corner_velocity", snapshot.corner_velocity);
  in.read("snapshot/centre_displacement", snapshot.centre_displacement);
  in.read("snapshot/centre_velocity", snapshot.centre_velocity);
  if (!in.status().ok()) return in.status();
  return snapshot;
}

}  // namespace

fs::path snapshot_archive_of(const fs::path& checkpoint) {
  return fs::path(checkpoint.string() + ".snapshots");
}

void remove_run_checkpoint(const fs::path& checkpoint) {
  std::error_code ec;
  fs::remove(checkpoint, ec);
  fs::remove(checkpoint.string() + ".partial", ec);
  fs::remove_all(snapshot_archive_of(checkpoint), ec);
}

RunCheckpoints::RunCheckpoints(fs::path path) : path_(std::move(path)) {}

Result<std::uint64_t> RunCheckpoints::save(const Simulation& sim,
                                           std::span<const Recorder* const> recorders,
                                           const ResultWriter* writer) {
  std::uint64_t bytes = 0;
  const fs::path archive = snapshot_archive_of(path_);
  if (archive != archive_) {
    // Archived elsewhere (a run resumed from another file) or not at all:
    // start this archive afresh, without what an earlier run left in it.
    std::error_code ec;
    fs::remove_all(archive, ec);
    archive_ = archive;
    archived_.clear();
  }
  const std::uint64_t snapshots = writer ? writer->snapshot_count() : 0;
  if (archived_.size() < snapshots) {
    std::error_code ec;
    fs::create_directory(archive_, ec);  // not its parents: the checkpoint's directory must exist
    if (ec) {
      return Status(StatusCode::kUnavailable, "checkpoint " + path_.string() + ": cannot create " +
                                                  archive_.string() + ": " + ec.message());
    }
  }
  for (std::uint64_t i = archived_.size(); i < snapshots; ++i) {
    // One snapshot in memory at a time, each read back and written once.
    Result<Snapshot> snapshot = writer->read_snapshot(i);
    if (!snapshot.ok()) return snapshot.status();
    const fs::path file = snapshot_file(archive_, i);
    Result<Sha256Digest> digest = archive_snapshot(file, snapshot.value());
    if (!digest.ok()) return digest.status();
    archived_.push_back(digest.value());
    std::error_code ec;
    bytes += fs::file_size(file, ec);
  }

  auto created = CheckpointWriter::create(path_);
  if (!created.ok()) return created.status();
  CheckpointWriter& out = created.value();
  write_identity(out, CheckpointIdentity::of(sim.model()));
  write_state(out, sim);
  for (const Recorder* r : recorders) r->save(out);
  out.put_scalar("snapshots/count", snapshots);
  static_assert(sizeof(Sha256Digest) == 32);
  out.put("snapshots/sha256",
          std::span<const std::uint8_t>(archived_.empty() ? nullptr : archived_.front().data(),
                                        snapshots * sizeof(Sha256Digest)));
  bytes += out.bytes_written();
  LDEM_RETURN_IF_ERROR(out.finish());
  return bytes;
}

Status RunCheckpoints::resume(const fs::path& from, Simulation& sim,
                              std::span<Recorder* const> recorders, ResultWriter* writer) {
  auto opened = CheckpointReader::open(from);
  if (!opened.ok()) return opened.status();
  CheckpointReader& in = opened.value();
  LDEM_RETURN_IF_ERROR(check_identity(in, CheckpointIdentity::of(sim.model())));
  read_state(in, sim);
  for (Recorder* r : recorders) r->restore(in);
  const auto snapshots = in.read_scalar<std::uint64_t>("snapshots/count");
  std::vector<std::uint8_t> digests;
  in.read("snapshots/sha256", digests);
  if (in.status().ok() && digests.size() != snapshots * sizeof(Sha256Digest)) {
    in.fail(in.corrupt("'snapshots/sha256' has " + std::to_string(digests.size()) + " bytes for " +
                       std::to_string(snapshots) + " snapshots"));
  }
  if (!in.status().ok()) return in.status();
  std::vector<Sha256Digest> archived(snapshots);
  if (snapshots > 0) std::memcpy(archived.data(), digests.data(), digests.size());
  if (writer != nullptr) {
    for (const Recorder* r : recorders) {
      const auto* recorder = dynamic_cast<const SnapshotRecorder*>(r);
      if (recorder != nullptr && recorder->taken() != snapshots) {
        return Status(StatusCode::kFailedPrecondition,
                      "checkpoint " + from.string() + " holds " + std::to_string(snapshots) +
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
      Result<Snapshot> snapshot =
          read_archived_snapshot(snapshot_file(snapshot_archive_of(from), i), archived[i], from);
      if (!snapshot.ok()) return snapshot.status();
      LDEM_RETURN_IF_ERROR(writer->write_snapshot(snapshot.value()));
    }
  }
  archive_ = snapshot_archive_of(from);
  archived_ = std::move(archived);
  return {};
}

}  // namespace ldem
