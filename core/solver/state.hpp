// SPDX-License-Identifier: Apache-2.0
// The dynamic state of a run: everything a checkpoint must hold.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "lattice/aligned.hpp"
#include "lattice/lattice.hpp"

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

/// A bar that broke: its family, the slot of its start node, and when.
struct BarBreak {
  std::uint8_t family = 0;
  std::uint32_t slot = 0;
  std::uint64_t step = 0;  // the step whose strains broke it: it broke at t_step
};

/// Per-bar damage (SPEC 2.3), indexed like Lattice::stiffness; empty arrays
/// when no material has damage.
struct BarDamageState {
  /// kappa: the largest tensile strain each bar has reached (0 if none).
  std::array<AlignedVector<float>, kBarFamilyCount> max_strain;
  /// E_secant / E_intact in tension (1 intact, 0 broken), from max_strain.
  std::array<AlignedVector<float>, kBarFamilyCount> tension_ratio;
  std::vector<BarBreak> breaks;  // in order of step, then family, then slot
  bool enabled() const { return !max_strain[0].empty(); }
};

struct State {
  NodeState corners, centres;
  BarDamageState damage;
  std::uint64_t step = 0;  // n: u holds u^n, v holds v^{n-1/2}
  NodeState& nodes(NodeKind kind) { return kind == NodeKind::Corner ? corners : centres; }
  const NodeState& nodes(NodeKind kind) const {
    return kind == NodeKind::Corner ? corners : centres;
  }
};

/// Update coefficients of the central-difference step with damping c taken
/// at the mid-step velocity:
///   v^{n+1/2} = a v^{n-1/2} + b F^n,  a = (m - c dt/2)/(m + c dt/2), b = dt/(m + c dt/2).
/// One (a, b) per node serves its three DOFs; held DOFs have a = b = 0. Where
/// a whole row is held in one axis (a symmetry or fixed face across the rows)
/// `row_held` says so; every other DOF that differs from its node is listed
/// with its own a, b by row: held ones on a face across the row, and DOFs
/// with a face dashpot. That is 16 bytes a node where per-DOF arrays took
/// 48, and the sweep stays branch-free. For the ledger, per node:
/// `damping_dt` is the material's c dt, `layer_damping_dt` the absorbing
/// layer's (empty when the lattice has no layer).
struct NodeCoefficients {
  struct DofCoefficients {
    std::uint32_t slot = 0;
    std::uint8_t axis = 0;
    double a = 0, b = 0;
  };
  std::size_t row_stride = 0;
  AlignedVector<double> a, b;
  std::vector<std::uint8_t> row_held;        // per row: bit `axis` set if every node holds it
  std::vector<DofCoefficients> own;          // in (slot, axis) order
  std::vector<std::uint32_t> own_row_begin;  // own[own_row_begin[r] ..] lie in row r
  AlignedVector<double> damping_dt;
  AlignedVector<double> layer_damping_dt;

  /// The coefficient b of one DOF (apply_forces and apply_prescribed).
  double b_of(int axis, std::size_t slot) const {
    if (row_held[slot / row_stride] & (1u << axis)) return 0.0;
    const auto it =
        std::lower_bound(own.begin(), own.end(), std::pair<std::size_t, int>(slot, axis),
                         [](const DofCoefficients& d, const std::pair<std::size_t, int>& key) {
                           return d.slot != key.first ? d.slot < key.first : d.axis < key.second;
                         });
    return it != own.end() && it->slot == slot && it->axis == axis ? it->b : b[slot];
  }
};

}  // namespace ldem
