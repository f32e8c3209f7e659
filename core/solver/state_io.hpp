// SPDX-License-Identifier: Apache-2.0
// The solver's dynamic state and energy ledger in a checkpoint: the one place
// a Simulation is serialised (docs/checkpoints.md). Every array of State is
// stored under its own name; a new array is one put() in write_state() and
// one read() in read_state().
#pragma once

#include "common/checkpoint_file.hpp"
#include "solver/simulation.hpp"

namespace ldem {

/// Stores the state and ledger of `sim` between steps (after commit_step()).
void write_state(CheckpointWriter& out, const Simulation& sim);
/// Restores what write_state() stored into `sim` (made from the same model);
/// errors are kept in `in`, and `sim` is unchanged after one.
void read_state(CheckpointReader& in, Simulation& sim);

}  // namespace ldem
