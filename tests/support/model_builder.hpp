// SPDX-License-Identifier: Apache-2.0
// Small models built in code for unit tests of the physics, so that those
// tests do not depend on the scenario validator (which has its own tests).
#pragma once

#include <stdexcept>
#include <utility>

#include "lattice/lattice.hpp"
#include "model/model.hpp"
#include "solver/prepare.hpp"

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

/// prepare() of a model built in code; one that fails its checks throws,
/// which fails the test.
inline Prepared prepared(const Model& m) {
  Result<Prepared> p = prepare(m);
  if (!p.ok()) throw std::runtime_error("prepare: " + p.status().to_string());
  return std::move(p).value();
}

}  // namespace ldem::testing
