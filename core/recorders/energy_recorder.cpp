// SPDX-License-Identifier: Apache-2.0
#include "recorders/energy_recorder.hpp"

#include <cmath>
#include <string>

namespace ldem {

Status EnergyRecorder::after_step(const Simulation& sim, bool last_step) {
  const std::uint64_t n = sim.step_index();
  const double t_half = (double(n) + 0.5) * sim.dt();  // where the balance closes
  if (!clock_.due(t_half) && !last_step) return {};
  clock_.mark(t_half);
  const EnergyLedger& l = sim.ledger();
  const double kinetic = sim.kinetic_energy();
  const double elastic = sim.mixed_elastic_energy();
  const double residual =
      l.external_work - (kinetic + elastic + l.damping + l.absorbed + l.fracture);
  series_.time.push_back(t_half);
  series_.kinetic.push_back(kinetic);
  series_.elastic.push_back(elastic);
  series_.damping.push_back(l.damping);
  series_.absorbed.push_back(l.absorbed);
  series_.fracture.push_back(l.fracture);
  series_.external_work.push_back(l.external_work);
  series_.residual.push_back(residual);
  max_abs_residual_ = std::max(max_abs_residual_, std::abs(residual));
  max_work_ = std::max(max_work_, std::abs(l.external_work));
  if (on_sample_) on_sample_(series_, series_.size() - 1);
  return {};
}

void EnergyRecorder::save(CheckpointWriter& out) const {
  out.put_scalar("energy/next_due", clock_.next_due());
  for (const EnergyField& field : kEnergyFields) {
    out.put(std::string("energy/") + field.name, series_.*field.values);
  }
  out.put_scalar("energy/max_abs_residual", max_abs_residual_);
  out.put_scalar("energy/max_work", max_work_);
}

void EnergyRecorder::restore(CheckpointReader& in) {
  clock_.resume_at(in.read_scalar<double>("energy/next_due"));
  for (const EnergyField& field : kEnergyFields) {
    in.read(std::string("energy/") + field.name, series_.*field.values);
  }
  max_abs_residual_ = in.read_scalar<double>("energy/max_abs_residual");
  max_work_ = in.read_scalar<double>("energy/max_work");
}

double EnergyRecorder::max_relative_residual() const {
  return max_work_ > 0 ? max_abs_residual_ / max_work_ : 0.0;
}

}  // namespace ldem
