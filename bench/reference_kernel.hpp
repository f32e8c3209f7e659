// SPDX-License-Identifier: Apache-2.0
// The speed anchor of the benchmark: a hand-tuned minimal time step for the
// body-centred cubic bar lattice, written apart from the core so that it owes
// nothing to the core's layout. Geometrically nonlinear bars with per-bar
// stiffness, node-centric gather of the 14 bar ends of every node, leapfrog
// update; padding all round so that no loop has a branch. It has none of the
// core's features (damping, absorbing faces, loads, energies): it is the
// hardware's limit for this work, not a solver.
#pragma once

#include <cstdint>

namespace ldem::bench {

struct ReferenceTiming {
  std::uint64_t nodes = 0;
  std::uint64_t bars = 0;       // counted from the bars that have stiffness
  double seconds_per_step = 0;  // median over the repetitions
  double resident_bytes = 0;    // peak resident set after the run
};

/// Times `steps` steps of the reference kernel on nx x ny x nz cells with
/// `threads` OpenMP threads: 3 warm-up steps, then 5 repetitions, median.
ReferenceTiming time_reference_kernel(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz,
                                      int threads, int steps);

}  // namespace ldem::bench
