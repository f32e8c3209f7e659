// SPDX-License-Identifier: Apache-2.0
// Excitations turned into per-DOF loads on the lattice (SPEC 2.5).
#pragma once

#include <cstdint>
#include <vector>

#include "lattice/lattice.hpp"

namespace ldem {

/// One DOF of one node.
struct Dof {
  NodeKind kind = NodeKind::Corner;
  std::uint32_t slot = 0;
  std::uint8_t axis = 0;
};

/// A force on one DOF: sum over its terms of weight * f(t) (N).
struct ForcedDof {
  Dof dof;
  struct Term {
    std::uint32_t excitation = 0;  // index into model.excitations
    double weight = 0;             // N per unit of the time function
  };
  std::vector<Term> terms;
  /// Index into NodalLoads::prescribed of a prescribed displacement of the
  /// same DOF, or -1. While that one drives the DOF the force does nothing:
  /// the reaction supplies whatever force the motion needs.
  std::int32_t prescribed = -1;
};

/// A DOF whose displacement follows the excitation (m) from its stage's
/// start until release_time.
struct PrescribedDof {
  Dof dof;
  std::uint32_t excitation = 0;
  double release_time = 0;  // s; +infinity when never released
  double start_time = 0;    // s: the start of its stage
};

struct NodalLoads {
  std::vector<ForcedDof> forced;
  std::vector<PrescribedDof> prescribed;
};

/// Point forces at their nearest node; pressure patches by tributary area
/// (each face cell gives a quarter of its area inside the patch to each of
/// its four corners, so the total force is exactly pressure * patch area);
/// prescribed displacements at their nearest node.
NodalLoads build_nodal_loads(const Model& model, const Lattice& lattice);

}  // namespace ldem
