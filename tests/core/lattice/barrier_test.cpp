// SPDX-License-Identifier: Apache-2.0
// Materials and barriers (SPEC 2.6, Eq. 20): an interface between two
// materials, a barrier of the ground's own material, a stiff barrier.
#include <gtest/gtest.h>

#include <cmath>

#include "run/run.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

RunOutcome run_in_memory(const Model& m) {
  RunObserver quiet;
  RunRequest request;
  request.model = &m;
  auto out = run(request, quiet);
  EXPECT_TRUE(out.ok()) << out.status().to_string();
  return std::move(out).value();
}

// Cells whose centres lie in [x0, x1] x [z0, z1] (all y) take material m.
void assign(Model& model, std::uint16_t m, double x0, double x1, double z0, double z1) {
  const double l = model.domain.cell_size;
  for (std::uint32_t k = 0; k < model.domain.nz; ++k) {
    for (std::uint32_t j = 0; j < model.domain.ny; ++j) {
      for (std::uint32_t i = 0; i < model.domain.nx; ++i) {
        const double x = (i + 0.5) * l, z = (k + 0.5) * l;
        if (x >= x0 && x <= x1 && z >= z0 && z <= z1)
          model.cell_material[model.cell_index(i, j, k)] = m;
      }
    }
  }
}

// A 2.5-D slab like Simulation 1 (symmetry on x_min and the y faces), with
// a vertical surface burst near x = 0 and a surface line behind x = 10 m.
Model slab() {
  Model m = testing::box_model(80, 2, 24);
  m.faces = {BoundaryKind::Symmetry, BoundaryKind::Absorbing, BoundaryKind::Symmetry,
             BoundaryKind::Symmetry, BoundaryKind::Absorbing, BoundaryKind::Free};
  m.excitations.push_back({"load", 1000, TimeFunction(SineBurst{50, 0.0, 0.1}),
                           PressureTarget{Face::ZMax, {{0, 0, 0}, {1.0, 1.0, 0}}}});
  m.end_time = 0.15;
  m.outputs.energy_interval = 0.01;
  m.outputs.lines.push_back({"surface", {10.25, 0.25, 11.75}, {30.25, 0.25, 11.75}, 41});
  return m;
}

std::vector<double> peak_uz(const LineRecord& line) {
  std::vector<double> peak(line.nodes.size(), 0.0);
  for (std::size_t s = 0; s < line.time.size(); ++s) {
    for (std::size_t p = 0; p < peak.size(); ++p) {
      peak[p] = std::max(peak[p], std::abs(line.displacement[s * peak.size() + p][2]));
    }
  }
  return peak;
}

TEST(Barrier, OfTheGroundsOwnMaterialChangesNothing) {
  Model without = slab();
  without.fixed_dt = testing::prepared(without).time_step.dt;  // the same step for both
  Model with = without;
  with.materials.push_back({"same_as_ground", 0.33e9, 0.25, 1750, 0.0});
  assign(with, 1, 10.0, 10.5, 8.0, 12.0);
  const std::vector<double> a = peak_uz(run_in_memory(without).records.lines[0]);
  const std::vector<double> b = peak_uz(run_in_memory(with).records.lines[0]);
  for (std::size_t p = 0; p < a.size(); ++p) {
    ASSERT_GT(a[p], 0);
    EXPECT_EQ(b[p] / a[p], 1.0) << "point " << p;  // r_uz = 1 exactly
  }
}

TEST(Barrier, StiffBarrierReducesThePeakDisplacementJustBehindIt) {
  const Model without = slab();
  Model with = slab();
  with.materials.push_back({"concrete", 11.3e9, 0.25, 2397.5, 0.0});
  assign(with, 1, 10.0, 10.5, 7.0, 12.0);  // 5 m deep, 0.5 m wide, at x = 10 m
  const std::vector<double> a = peak_uz(run_in_memory(without).records.lines[0]);
  const std::vector<double> b = peak_uz(run_in_memory(with).records.lines[0]);
  // Points 1..4 are 0.5..2 m behind the barrier's far face.
  for (std::size_t p = 1; p <= 4; ++p) {
    std::printf("x = %.2f m: r_uz = %.3f\n", 10.25 + 0.5 * p, b[p] / a[p]);
    EXPECT_LT(b[p] / a[p], 0.9) << "point " << p;
  }
}

TEST(Interface, PWaveReflectsAndTransmitsWithTheImpedanceContrast) {
  // A plane P wave in a laterally constrained column (symmetry sides) goes
  // down from material 1 into material 2 (4x stiffer, same density: impedance
  // ratio Z2/Z1 = 2). Displacement (and velocity) coefficients:
  // R = (Z1 - Z2)/(Z1 + Z2) = -1/3, T = 2 Z1/(Z1 + Z2) = 2/3. The pulse's dominant wavelength is 32
  // cells in material 1, so lattice dispersion changes its peak by well under 3 %.
  Model m = testing::box_model(2, 2, 200);  // z: 0..100 m, top at 100
  m.faces = {BoundaryKind::Symmetry, BoundaryKind::Symmetry, BoundaryKind::Symmetry,
             BoundaryKind::Symmetry, BoundaryKind::Fixed,    BoundaryKind::Free};
  m.materials.push_back({"stiff", 4 * 0.33e9, 0.25, 1750, 0.0});
  assign(m, 1, 0, 1.0, 0, 50.0);  // interface at z = 50 m
  const double f = 30;            // Ricker peak: lambda_1 = 475.7 / 30 = 15.9 m
  m.excitations.push_back({"pulse", 1e4, TimeFunction(Ricker{f, 0.05}),
                           PressureTarget{Face::ZMax, {{0, 0, 0}, {1.0, 1.0, 0}}}});
  m.outputs.probe_interval = 0;
  m.outputs.probes.push_back({"above", {0.5, 0.5, 75.0}});  // 25 m above the interface
  m.outputs.probes.push_back({"below", {0.5, 0.5, 25.0}});  // 25 m below it
  m.end_time = 0.25;
  const RunOutcome out = run_in_memory(m);
  const double v1 = m.materials[0].p_wave_speed();
  // At "above": the incident pulse peaks at 0.05 + 25/v1 s, the reflection 50/v1 s later.
  const double split = 0.05 + 50 / v1;
  // Velocities: a pressure pulse gives a particle velocity of the pulse's
  // own (Ricker) shape, whose central lobe has a clear sign; the displacement
  // is its integral, with two lobes of equal size.
  double incident = 0, reflected = 0, transmitted = 0;
  const ProbeRecord& above = out.records.probes[0];
  for (std::size_t s = 0; s < above.time.size(); ++s) {
    const double u = above.velocity[s][2];
    if (above.time[s] < split && std::abs(u) > std::abs(incident)) incident = u;
    if (above.time[s] >= split && std::abs(u) > std::abs(reflected)) reflected = u;
  }
  for (const auto& u : out.records.probes[1].velocity) {
    if (std::abs(u[2]) > std::abs(transmitted)) transmitted = u[2];
  }
  const double r = reflected / incident, t = transmitted / incident;
  std::printf("interface Z2/Z1 = 2: R = %.4f (theory %.4f), T = %.4f (theory %.4f)\n", r, -1.0 / 3,
              t, 2.0 / 3);
  EXPECT_NEAR(r / (-1.0 / 3), 1.0, 0.03);
  EXPECT_NEAR(t / (2.0 / 3), 1.0, 0.03);
}

}  // namespace
}  // namespace ldem
