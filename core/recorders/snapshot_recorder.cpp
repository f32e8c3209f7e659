// SPDX-License-Identifier: Apache-2.0
#include "recorders/snapshot_recorder.hpp"

#include <algorithm>
#include <cmath>

namespace ldem {

SnapshotRecorder::SnapshotRecorder(const std::vector<double>& times, double dt, std::uint64_t steps,
                                   Sink sink)
    : sink_(std::move(sink)) {
  for (double t : times) {
    const auto n = std::uint64_t(std::max(0.0, std::ceil(t / dt - 1e-9)));
    steps_.push_back(std::min(n, steps - 1));
  }
  std::sort(steps_.begin(), steps_.end());
  steps_.erase(std::unique(steps_.begin(), steps_.end()), steps_.end());
}

void SnapshotRecorder::before_step(const Simulation& sim) {
  if (!due(sim.step_index())) return;
  corner_v_old_ = sim.state().corners.v;
  centre_v_old_ = sim.state().centres.v;
}

Status SnapshotRecorder::after_step(const Simulation& sim, bool /*last_step*/) {
  if (!due(sim.step_index())) return {};
  ++next_;
  const LatticeGrid& g = sim.lattice().grid;
  Snapshot snap;
  snap.time = sim.time();
  snap.step = sim.step_index();
  auto fill = [&](const NodeState& s, const std::array<AlignedVector<double>, 3>& v_old,
                  std::uint32_t nx, std::uint32_t ny, std::uint32_t nz, bool corner,
                  std::vector<double>& u_out, std::vector<double>& v_out) {
    u_out.reserve(std::size_t(nx) * ny * nz * 3);
    v_out.reserve(std::size_t(nx) * ny * nz * 3);
    for (std::uint32_t k = 0; k < nz; ++k) {
      for (std::uint32_t j = 0; j < ny; ++j) {
        for (std::uint32_t i = 0; i < nx; ++i) {
          const std::size_t slot = corner ? g.corner_slot(i, j, k) : g.centre_slot(i, j, k);
          for (int a = 0; a < 3; ++a) {
            u_out.push_back(s.u[a][slot]);
            v_out.push_back(0.5 * (v_old[a][slot] + s.v[a][slot]));
          }
        }
      }
    }
  };
  fill(sim.state().corners, corner_v_old_, g.nx + 1, g.ny + 1, g.nz + 1, true,
       snap.corner_displacement, snap.corner_velocity);
  fill(sim.state().centres, centre_v_old_, g.nx, g.ny, g.nz, false, snap.centre_displacement,
       snap.centre_velocity);
  return sink_(snap);
}

// The v_old copies are not stored: before_step() takes them afresh before
// every after_step() that reads them.
void SnapshotRecorder::save(CheckpointWriter& out) const {
  out.put_scalar("snapshot_recorder/next", std::uint64_t(next_));
}

void SnapshotRecorder::restore(CheckpointReader& in) {
  const auto next = in.read_scalar<std::uint64_t>("snapshot_recorder/next");
  if (in.status().ok() && next > steps_.size()) {
    in.fail(Status(StatusCode::kDataLoss,
                   "checkpoint " + in.path().string() + ": snapshot " + std::to_string(next) +
                       " is next, but the scenario asks for " + std::to_string(steps_.size()),
                   "CHECKPOINT_CORRUPT"));
    return;
  }
  next_ = std::size_t(next);
}

}  // namespace ldem
