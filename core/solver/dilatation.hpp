// SPDX-License-Identifier: Apache-2.0
// The nodal dilatation term of the dilatation lattice (docs/poisson.md):
//   U_v = sum_i 1/2 K_v V_i [r_i <theta_i>+^2 + <theta_i>-^2],
//   theta_i = w_i sum_{diagonals b of i} E_b,  E_b = (l_b^2 - L_d^2) / (2 L_d^2),
// with r_i the smallest tension ratio of the node's diagonals (1 intact) and
// E_b the bar's Green strain (its linear part when linearised; to first order
// the engineering strain, and it needs no square root or division). Its force
// on each diagonal is (q_i + q_j) d_b along the current bar vector d_b, with
// the bar load q_i = w_i dU_v/dtheta_i / L_d^2: central forces, an exact potential.
#pragma once

#include <array>

#include "lattice/lattice.hpp"
#include "solver/state.hpp"

namespace ldem {

/// N: the bar load q of every node by slot, derived from u each step (no
/// checkpoint holds it); zero for ghosts and nodes without the term.
struct DilatationLoads {
  AlignedVector<double> corner, centre;
};

/// Per node slot, the smallest tension ratio of its diagonals (1 without damage).
struct NodeTensionRatios {
  AlignedVector<float> corner, centre;
};

/// The bar loads of state.u into `loads` (sized to the slot counts).
void dilatation_loads(const Lattice& lattice, const State& state, Geometry geometry,
                      DilatationLoads& loads);

/// J: U_v at state.u, or with `mixed` the form 1/2 K_v V f theta(u) theta(u_next)
/// (f the tension factor at u) that closes the discrete energy balance, as
/// the bars' mixed energy does.
double dilatation_energy(const Lattice& lattice, const State& state, Geometry geometry, bool mixed);

/// The smallest tension ratio of each node's diagonals, from state.damage.
void node_tension_ratios(const Lattice& lattice, const State& state, NodeTensionRatios& ratios);

/// J: the energy the dilatation term loses when the nodes' ratios fall from
/// `ratios` (before the damage update) to those of state.damage, in the mixed
/// form that closes the step's balance: sum 1/2 K_v V theta(u^{n-1}) theta(u^n)
/// (r_before - r_after) over nodes in tension at both, >= 0, booked as
/// fracture. Leaves the new ratios in `ratios`, the next step's "before". With
/// `previous_in_u_next` state.u_next holds u^{n-1} (between steps it does,
/// except after set_state()); otherwise theta(u^n) stands in for it.
double dilatation_fracture(const Lattice& lattice, const State& state, Geometry geometry,
                           NodeTensionRatios& ratios, bool previous_in_u_next);

}  // namespace ldem
