// SPDX-License-Identifier: Apache-2.0
// The stability limit of central differences on the assembled lattice:
// dt_max = 2 / omega_max (SPEC 2.2).
#pragma once

#include <stop_token>

#include "lattice/lattice.hpp"

namespace ldem {

struct StabilityEstimate {
  double omega_max = 0;       // rad/s: estimate of the highest natural frequency
  double dt_limit = 0;        // s: 2 / omega_max
  int iterations = 0;         // Lanczos steps taken
  double relative_bound = 0;  // the Ritz residual bound, relative to omega_max^2
  bool cancelled = false;     // stopped before converging: the figures mean nothing
};

/// Estimates omega_max^2, the largest eigenvalue of K x = lambda M x over the
/// free DOFs, by Lanczos iteration with the kernel's own (linearised) force
/// routine; the Ritz residual bound is added to the Ritz value, so the
/// estimate errs towards a smaller step. Deterministic. A stop requested
/// through `stop` ends the iteration early with `cancelled` set.
StabilityEstimate estimate_stability(const Lattice& lattice, int max_iterations = 80,
                                     std::stop_token stop = {});

}  // namespace ldem
