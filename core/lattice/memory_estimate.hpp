// SPDX-License-Identifier: Apache-2.0
// Bytes a run's lattice, state and coefficients take, from the grid alone.
#pragma once

#include <cstdint>

#include "lattice/lattice_grid.hpp"

namespace ldem {

/// Per corner slot: mass, damping, 3 DOF masks, 3 edge stiffnesses (float),
/// u, u_next, v (9 doubles), a and b per DOF and c dt (7 doubles).
inline constexpr std::uint64_t kBytesPerCornerSlot = 8 + 8 + 3 + 3 * 4 + 9 * 8 + 7 * 8;
/// Per centre slot: as a corner, with 11 stiffnesses (3 centre bars, 8 diagonals).
inline constexpr std::uint64_t kBytesPerCentreSlot = 8 + 8 + 3 + 11 * 4 + 9 * 8 + 7 * 8;

/// With damage, per bar slot: eps_p, eps_r, kappa and the tension ratio (4 floats).
inline constexpr std::uint64_t kDamageBytesPerBarSlot = 4 * 4;

/// With the dilatation term, per node slot: K_v V, the weight and the step's
/// bar load q (3 doubles), and the diagonal mask (1 byte).
inline constexpr std::uint64_t kDilatationBytesPerSlot = 3 * 8 + 1;

inline std::uint64_t estimate_state_bytes(const LatticeGrid& g, bool damage = false,
                                          bool dilatation = false) {
  const std::uint64_t bar_slots = g.corner_slots() * 3 + g.centre_slots() * 11;
  return g.corner_slots() * kBytesPerCornerSlot + g.centre_slots() * kBytesPerCentreSlot +
         (damage ? bar_slots * kDamageBytesPerBarSlot : 0) +
         (dilatation ? (g.corner_slots() + g.centre_slots()) * kDilatationBytesPerSlot : 0);
}

}  // namespace ldem
