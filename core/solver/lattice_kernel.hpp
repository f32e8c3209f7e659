// SPDX-License-Identifier: Apache-2.0
// The lattice kernel: bar forces gathered node by node (owner writes, so the
// bits are the same for any thread count), the central-difference update, and
// the bar energy. One inline bar evaluator serves them all.
#pragma once

#include <array>

#include "lattice/lattice.hpp"
#include "solver/dilatation.hpp"
#include "solver/state.hpp"

namespace ldem {

using ForceField = std::array<AlignedVector<double>, 3>;

/// Energy (J) dissipated in one step, each part sum of c dt |(v^{n-1/2} + v^{n+1/2})/2|^2.
struct StepDissipation {
  double damping = 0;   // by the material's mass-proportional damping
  double absorbed = 0;  // by the absorbing layer's
};

/// One central-difference step for every node: F^n = F_int(u^n) from `state.u`,
/// v^{n+1/2} = a v^{n-1/2} + b F^n into `state.v`, u^{n+1} = u^n + dt v^{n+1/2}
/// into `state.u_next`. Returns the energy the mass-proportional damping
/// (material and absorbing layer) dissipated in the step.
/// External loads and prescribed motion are applied afterwards by the caller.
/// With the dilatation term, `loads` is the step's work array for the bar loads.
StepDissipation integrate_step(const Lattice& lattice, const NodeCoefficients& corner_coefficients,
                               const NodeCoefficients& centre_coefficients, State& state, double dt,
                               Geometry geometry, DilatationLoads& loads);

/// Internal nodal forces F_int(u) (N) of displacement `state.u`, into the
/// given fields (resized to the slot counts).
void internal_forces(const Lattice& lattice, const State& state, Geometry geometry,
                     ForceField& corner_forces, ForceField& centre_forces);

/// Elastic energy (J): sum over bars of k e(u) e(w) / 2, with e the bar
/// elongation, u = state.u and w = state.u_next when `mixed`, else w = u,
/// plus the dilatation term's (dilatation_energy).
/// The mixed form is the one that closes the discrete energy balance exactly.
double elastic_energy(const Lattice& lattice, const State& state, Geometry geometry, bool mixed);

}  // namespace ldem
