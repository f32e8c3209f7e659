// SPDX-License-Identifier: Apache-2.0
// A validated model's discretisation, built once: the assembled lattice with
// its bar strengths, the checks that need it, the stability limit and the
// time step (SPEC 2.2). Simulation takes what prepare() gives.
#pragma once

#include <cstdint>
#include <stop_token>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "lattice/lattice.hpp"
#include "model/model.hpp"

namespace ldem {

/// The step a run takes and how many.
struct TimeStep {
  double dt = 0;            // s: time.fixed_dt, or safety_factor x the limit
  double limit = 0;         // s: 2 / omega_max of the assembled lattice
  std::uint64_t steps = 0;  // ceil(end_time / dt)
};

/// The time step rule: `fixed_dt` when given, else safety_factor x `limit`.
TimeStep time_step_for(const Model& model, double limit);

struct Prepared {
  Lattice lattice;  // assembled, with the bar strengths of damageable materials
  TimeStep time_step;
  /// What the lattice shows that the fields alone do not: probes on nodes of
  /// removed cells only, point forces on held DOFs.
  std::vector<std::string> warnings;
};

/// Assembles the lattice of a model from validate() and runs the checks that
/// need it, each problem a FieldViolation with its field path (any gives
/// Status::invalid_argument with all of them): a prescribed displacement on a
/// massless or held DOF, or two on one DOF; `time.fixed_dt` above the
/// stability limit; more than 2^53 steps; a model where nothing can move.
///
/// Cost: the lattice (about the run's own size) and a Lanczos estimate of the
/// highest frequency (80 force sweeps at most). Deterministic, and the same
/// for any thread count. A stop requested through `stop` (a client that left,
/// an admission deadline) ends it between the Lanczos steps with kCancelled.
Result<Prepared> prepare(const Model& model, std::stop_token stop = {});

/// validate()'s report of `model` completed with what prepare() derived: the
/// time step, its limit and the step count, and the lattice's warnings after
/// the others. What the result file records and `ldemctl validate` shows.
ModelReport prepared_report(const Model& model, const Prepared& prepared);

}  // namespace ldem
