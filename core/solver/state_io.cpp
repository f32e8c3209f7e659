// SPDX-License-Identifier: Apache-2.0
#include "solver/state_io.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace ldem {

// u_next is not stored, except with the dilatation term and damage: between
// steps it is scratch that compute_step() rewrites at every node, and its
// ghost slots, like u's, are zero; but there it also holds u^{n-1}, which the
// dilatation term's fracture booking reads (dilatation.hpp), so a resumed run
// books the same bits. Arrays are stored whole, ghost slots included.
// `lattice/dilatation` marks checkpoints written since the dilatation lattice
// exists: an older one of a model with the term ran on another lattice.
void write_state(CheckpointWriter& out, const Simulation& sim) {
  const State& s = sim.state();
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    out.put(std::string("state/corners/u_") + kAxes[a], s.corners.u[a]);
    out.put(std::string("state/corners/v_") + kAxes[a], s.corners.v[a]);
    out.put(std::string("state/centres/u_") + kAxes[a], s.centres.u[a]);
    out.put(std::string("state/centres/v_") + kAxes[a], s.centres.v[a]);
  }
  for (int f = 0; f < kBarFamilyCount; ++f) {
    out.put("state/damage/max_strain_" + std::to_string(f), s.damage.max_strain[f]);
    out.put("state/damage/tension_ratio_" + std::to_string(f), s.damage.tension_ratio[f]);
  }
  std::vector<std::uint8_t> break_family;
  std::vector<std::uint32_t> break_slot;
  std::vector<std::uint64_t> break_step;
  for (const BarBreak& b : s.damage.breaks) {
    break_family.push_back(b.family);
    break_slot.push_back(b.slot);
    break_step.push_back(b.step);
  }
  out.put("state/damage/break_family", break_family);
  out.put("state/damage/break_slot", break_slot);
  out.put("state/damage/break_step", break_step);
  out.put_scalar("state/step", s.step);
  out.put_scalar("lattice/dilatation", std::uint8_t(sim.lattice().has_dilatation()));
  if (sim.lattice().has_dilatation() && s.damage.enabled()) {
    out.put_scalar("state/previous_valid", std::uint8_t(sim.u_next_holds_previous()));
    for (int a = 0; a < 3; ++a) {
      out.put(std::string("state/corners/u_previous_") + kAxes[a], s.corners.u_next[a]);
      out.put(std::string("state/centres/u_previous_") + kAxes[a], s.centres.u_next[a]);
    }
  }
  const EnergyLedger& l = sim.ledger();
  out.put_scalar("ledger/external_work", l.external_work);
  out.put_scalar("ledger/damping", l.damping);
  out.put_scalar("ledger/absorbed", l.absorbed);
  out.put_scalar("ledger/fracture", l.fracture);
}

void read_state(CheckpointReader& in, Simulation& sim) {
  const LatticeGrid& g = sim.lattice().grid;
  State s;
  s.corners.resize(g.corner_slots());
  s.centres.resize(g.centre_slots());
  static constexpr const char* kAxes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    in.read(std::string("state/corners/u_") + kAxes[a], std::span<double>(s.corners.u[a]));
    in.read(std::string("state/corners/v_") + kAxes[a], std::span<double>(s.corners.v[a]));
    in.read(std::string("state/centres/u_") + kAxes[a], std::span<double>(s.centres.u[a]));
    in.read(std::string("state/centres/v_") + kAxes[a], std::span<double>(s.centres.v[a]));
  }
  // Damage arrays are empty unless the model has damage; create() sized them.
  const BarDamageState& sized = sim.state().damage;
  for (int f = 0; f < kBarFamilyCount; ++f) {
    s.damage.max_strain[f].resize(sized.max_strain[f].size());
    s.damage.tension_ratio[f].resize(sized.tension_ratio[f].size());
    in.read("state/damage/max_strain_" + std::to_string(f),
            std::span<float>(s.damage.max_strain[f]));
    in.read("state/damage/tension_ratio_" + std::to_string(f),
            std::span<float>(s.damage.tension_ratio[f]));
  }
  std::vector<std::uint8_t> break_family;
  std::vector<std::uint32_t> break_slot;
  std::vector<std::uint64_t> break_step;
  in.read("state/damage/break_family", break_family);
  in.read("state/damage/break_slot", break_slot);
  in.read("state/damage/break_step", break_step);
  if (in.status().ok() &&
      (break_slot.size() != break_family.size() || break_step.size() != break_family.size())) {
    in.fail(in.corrupt("the break lists have different lengths"));
  }
  for (std::size_t i = 0; in.status().ok() && i < break_family.size(); ++i) {
    s.damage.breaks.push_back({break_family[i], break_slot[i], break_step[i]});
  }
  s.step = in.read_scalar<std::uint64_t>("state/step");
  const bool dilatation = sim.lattice().has_dilatation();
  if (in.status().ok() && dilatation && !in.has("lattice/dilatation")) {
    in.fail(Status(StatusCode::kFailedPrecondition,
                   in.path().string() +
                       " was written before the dilatation lattice (docs/poisson.md): this "
                       "model's nu != 0.25 ran on the bars-only lattice there; start it afresh",
                   "CHECKPOINT_MISMATCH"));
    return;
  }
  bool previous = false;
  if (dilatation && sim.state().damage.enabled()) {
    previous = in.read_scalar<std::uint8_t>("state/previous_valid") != 0;
    for (int a = 0; a < 3; ++a) {
      in.read(std::string("state/corners/u_previous_") + kAxes[a],
              std::span<double>(s.corners.u_next[a]));
      in.read(std::string("state/centres/u_previous_") + kAxes[a],
              std::span<double>(s.centres.u_next[a]));
    }
  }
  EnergyLedger l;
  l.external_work = in.read_scalar<double>("ledger/external_work");
  l.damping = in.read_scalar<double>("ledger/damping");
  l.absorbed = in.read_scalar<double>("ledger/absorbed");
  l.fracture = in.read_scalar<double>("ledger/fracture");
  if (!in.status().ok()) return;
  if (s.step > sim.model().report.steps) {
    in.fail(in.corrupt("step " + std::to_string(s.step) + " is past the run's last step " +
                       std::to_string(sim.model().report.steps)));
    return;
  }
  sim.set_state(std::move(s), previous);
  sim.set_ledger(l);
}

}  // namespace ldem
