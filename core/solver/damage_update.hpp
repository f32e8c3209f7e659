// SPDX-License-Identifier: Apache-2.0
// The per-step damage update of the bilinear bars (SPEC 2.3): each bar once,
// at its start node, before the force sweep.
#pragma once

#include "lattice/lattice.hpp"
#include "solver/state.hpp"

namespace ldem {

/// Sizes `damage` for a lattice with damage: nothing reached (kappa 0), every
/// bar intact (tension ratio 1), no breaks. Leaves it empty otherwise.
void initialise_damage(const Lattice& lattice, BarDamageState& damage);

/// Brings every bar's damage to the strains of state.u (u^n, step n): kappa =
/// max(kappa, eps) (kept in float, the precision it is stored in), the tension
/// ratio from the bilinear law, and each bar that reached eps_r appended to
/// state.damage.breaks with step n. Returns the energy (J) this dissipated:
/// the change of sum k L0^2 dissipated_ratio(kappa), so the ledger's sum is
/// exactly dissipated_energy() of the final state. Same bits for any thread count.
double update_damage(const Lattice& lattice, State& state, Geometry geometry);

/// J: sum over bars of k L0^2 dissipated_ratio(kappa), the fracture energy the
/// damage state has dissipated.
double dissipated_energy(const Lattice& lattice, const BarDamageState& damage);

}  // namespace ldem
