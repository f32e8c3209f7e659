// SPDX-License-Identifier: Apache-2.0
// A specimen pulled apart in tension (SPEC 2.3): the force-displacement curve
// softens to zero, the ledger's fracture energy is the damage state's, which is
// the broken bars' G_f A* plus what the unbroken damaged bars dissipated, and
// the energy balance closes to well below 1e-3 of the work.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "lattice/bar_strength.hpp"
#include "recorders/damage_record.hpp"
#include "solver/bar_law.hpp"
#include "solver/damage_update.hpp"
#include "solver/lattice_kernel.hpp"
#include "solver/simulation.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

constexpr std::uint32_t kCellsX = 8, kCellsYZ = 2;
constexpr double kCell = 0.5, kRampTime = 0.1, kEndTime = 0.16, kPull = 2e-3;

// Clamped at x = 0, the face x = 4 m pulled along x by a slow ramp.
Model specimen() {
  Model m = testing::box_model(kCellsX, kCellsYZ, kCellsYZ, kCell);
  m.materials[0].damage = DamageModel{50, 0.3, 6.73, {0.5, 0.5, 0.5}, 11};
  m.materials[0].damping_ratio = 0.3;  // quasi-static: calm the waves the ramp sends
  m.reference_frequency = 100;
  m.faces[int(Face::XMin)] = BoundaryKind::Fixed;
  const TimeFunction ramp(Tabulated{{0, kRampTime}, {0, 1}});
  for (std::uint32_t k = 0; k <= kCellsYZ; ++k) {
    for (std::uint32_t j = 0; j <= kCellsYZ; ++j) {
      m.excitations.push_back(
          {"pull", kPull, ramp,
           PrescribedDisplacementTarget{{kCellsX * kCell, j * kCell, k * kCell}, Axis::X, {}}});
    }
  }
  m.stages.push_back({"", 0, kEndTime});
  m.end_time = kEndTime;
  return m;
}

TEST(DamageSpecimen, SoftensBreaksAndBalancesItsEnergy) {
  const Model m = specimen();
  auto created = Simulation::create(m, testing::prepared(m), {});
  ASSERT_TRUE(created.ok()) << created.status().message();
  Simulation& sim = *created.value();
  const Lattice& lat = sim.lattice();
  ASSERT_TRUE(lat.has_damage());
  std::vector<std::size_t> pulled;
  for (std::uint32_t k = 0; k <= kCellsYZ; ++k) {
    for (std::uint32_t j = 0; j <= kCellsYZ; ++j)
      pulled.push_back(lat.grid.corner_slot(kCellsX, j, k));
  }
  ForceField cf, zf;
  double peak_force = 0, peak_at = 0, max_work = 0, max_residual = 0, last_force = 0;
  bool softened_while_pulling = false;
  for (std::uint64_t n = 0; n < sim.time_step().steps; ++n) {
    // The pull force: minus the internal force on the driven face at u^n.
    internal_forces(lat, sim.state(), m.geometry, cf, zf);
    double force = 0;
    for (std::size_t s : pulled) force -= cf[0][s];
    const double t = sim.time();
    if (force > peak_force) {
      peak_force = force;
      peak_at = t;
    }
    if (t < kRampTime && peak_force > 0 && force < 0.5 * peak_force) softened_while_pulling = true;
    last_force = force;
    sim.compute_step();
    const EnergyLedger& l = sim.ledger();
    const double residual = l.external_work - (sim.kinetic_energy() + sim.mixed_elastic_energy() +
                                               l.damping + l.absorbed + l.fracture);
    max_work = std::max(max_work, std::abs(l.external_work));
    max_residual = std::max(max_residual, std::abs(residual));
    sim.commit_step();
  }
  const DamageRecord d = record_damage(sim);
  double broken_gf_area = 0, unbroken_dissipated = 0;
  std::size_t broken = 0, damaged = 0;
  for (std::size_t b = 0; b < d.family.size(); ++b) {
    if (d.broken[b]) {
      ++broken;
      broken_gf_area += d.fracture_energy[b] * d.fracture_area[b];
    } else if (d.max_strain[b] > d.peak_strain[b]) {
      ++damaged;
      const int f = d.family[b];
      const Vec3 x = lat.bar_vector(f);
      const double l0 = std::sqrt(x.x * x.x + x.y * x.y + x.z * x.z);
      const std::size_t slot =
          (f <= kEdgeZ ? lat.grid.corner_slot(d.start_node[3 * b], d.start_node[3 * b + 1],
                                              d.start_node[3 * b + 2])
                       : lat.grid.centre_slot(d.start_node[3 * b], d.start_node[3 * b + 1],
                                              d.start_node[3 * b + 2]));
      unbroken_dissipated +=
          lat.bar_stiffness(f, slot) * l0 * l0 *
          dissipated_ratio(d.max_strain[b], d.peak_strain[b], d.rupture_strain[b]);
    }
  }
  const double fracture = sim.ledger().fracture;
  std::printf(
      "peak pull %.4g N at t = %.4f s, final %.3g N; %zu broken, %zu damaged bars; "
      "fracture %.6g J = broken G_f A* %.6g J + unbroken %.6g J; residual/work %.2e\n",
      peak_force, peak_at, last_force, broken, damaged, fracture, broken_gf_area,
      unbroken_dissipated, max_residual / max_work);
  // The curve rises, peaks and softens to nothing: the specimen is in two pieces.
  EXPECT_TRUE(softened_while_pulling);
  EXPECT_LT(peak_at, kRampTime);
  EXPECT_LT(std::abs(last_force), 0.01 * peak_force);
  EXPECT_GT(broken, 0u);
  EXPECT_EQ(sim.state().damage.breaks.size(), broken);
  // The ledger's sum of the steps' increments is the damage state's energy.
  EXPECT_NEAR(fracture, dissipated_energy(lat, sim.state().damage), 1e-12 * fracture);
  EXPECT_NEAR(d.dissipated, fracture, 1e-12 * fracture);
  // Each broken bar dissipated G_f A*; the float storage of eps_p and eps_r
  // (6e-8 relative each) bounds the difference.
  EXPECT_NEAR(fracture, broken_gf_area + unbroken_dissipated, 1e-6 * fracture);
  EXPECT_LT(max_residual, 1e-3 * max_work);
}

}  // namespace
}  // namespace ldem
