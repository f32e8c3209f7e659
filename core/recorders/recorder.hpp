// SPDX-License-Identifier: Apache-2.0
// Recorders observe the simulation between steps, each at its own interval
// (HOOMD's analyzers, SPECFEM++'s periodic tasks). They never change state.
#pragma once

#include <cmath>

#include "common/status.hpp"
#include "solver/simulation.hpp"

namespace ldem {

class Recorder {
 public:
  virtual ~Recorder() = default;
  /// Before compute_step() of step n: keep what a sample at n needs (v^{n-1/2}).
  virtual void before_step(const Simulation& sim) { (void)sim; }
  /// After compute_step() of step n: u = u^n, u_next = u^{n+1}, v = v^{n+1/2}.
  virtual Status after_step(const Simulation& sim, bool last_step) = 0;
};

/// Every `every` steps, counted from step 0, and never zero.
inline std::uint64_t steps_per_interval(double interval, double dt) {
  if (!(interval > 0)) return 1;
  const double n = std::floor(interval / dt + 1e-9);
  return n < 1 ? 1 : std::uint64_t(n);
}

}  // namespace ldem
