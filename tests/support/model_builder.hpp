// SPDX-License-Identifier: Apache-2.0
// Small models built in code for unit tests of the physics, so that those
// tests do not depend on the scenario validator (which has its own tests).
#pragma once

#include <cmath>

#include "lattice/lattice.hpp"
#include "model/model.hpp"
#include "solver/stable_step.hpp"

namespace ldem::testing {

/// A homogeneous box of nx*ny*nz cells of side l with all faces free.
inline Model box_model(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz, double l = 0.5,
                       double young_modulus = 0.33e9, double poisson_ratio = 0.25,
                       double density = 1750) {
  Model m;
  m.name = "test";
  m.domain.nx = nx;
  m.domain.ny = ny;
  m.domain.nz = nz;
  m.domain.cell_size = l;
  m.materials.push_back({"ground", young_modulus, poisson_ratio, density, 0.0});
  m.cell_material.assign(std::size_t(nx) * ny * nz, 0);
  m.faces.fill(BoundaryKind::Free);
  m.end_time = 0;
  m.outputs.energy_interval = 0;
  return m;
}

/// Fills the parts of the report the solver needs: dt from the stability
/// estimate (or the fixed step) and the step count for `end_time`.
inline void derive_time_step(Model& m) {
  const LatticeGrid g(m.domain.nx, m.domain.ny, m.domain.nz);
  m.report.cells = g.cell_count();
  m.report.nodes = g.node_count();
  m.report.bars = g.bar_count();
  m.report.dt_limit = estimate_stability(assemble(m)).dt_limit;
  m.report.dt = m.fixed_dt ? *m.fixed_dt : m.safety_factor * m.report.dt_limit;
  m.report.steps = std::uint64_t(std::ceil(m.end_time / m.report.dt - 1e-9));
}

}  // namespace ldem::testing
