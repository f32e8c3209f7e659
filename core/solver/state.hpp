// SPDX-License-Identifier: Apache-2.0
// The dynamic state of a run: everything a checkpoint must hold.
#pragma once

#include <array>
#include <cstdint>

#include "lattice/aligned.hpp"
#include "lattice/lattice_grid.hpp"

namespace ldem {

/// Displacements (m) and velocities (m/s) of one node kind, by slot and axis.
/// Central differences keep u at whole steps and v at half steps; `u_next`
/// receives u^{n+1} while `u` still holds u^n, so that no node sees a
/// neighbour's new position within a step (and the energy recorder sees both).
struct NodeState {
  std::array<AlignedVector<double>, 3> u, u_next, v;
  void resize(std::size_t slots) {
    for (int a = 0; a < 3; ++a) {
      u[a].assign(slots, 0.0);
      u_next[a].assign(slots, 0.0);
      v[a].assign(slots, 0.0);
    }
  }
  void swap_positions() {
    for (int a = 0; a < 3; ++a) u[a].swap(u_next[a]);
  }
};

struct State {
  NodeState corners, centres;
  std::uint64_t step = 0;  // n: u holds u^n, v holds v^{n-1/2}
  NodeState& nodes(NodeKind kind) { return kind == NodeKind::Corner ? corners : centres; }
  const NodeState& nodes(NodeKind kind) const {
    return kind == NodeKind::Corner ? corners : centres;
  }
};

/// Per-DOF update coefficients of the central-difference step with damping c
/// taken at the mid-step velocity:
///   v^{n+1/2} = a v^{n-1/2} + b F^n,  a = (m - c dt/2)/(m + c dt/2), b = dt/(m + c dt/2).
/// Held DOFs have a = b = 0. For the ledger, per node: `damping_dt` is the
/// material's c dt, `layer_damping_dt` the absorbing layer's (empty when the
/// lattice has no layer).
struct NodeCoefficients {
  std::array<AlignedVector<double>, 3> a, b;
  AlignedVector<double> damping_dt;
  AlignedVector<double> layer_damping_dt;
};

}  // namespace ldem
