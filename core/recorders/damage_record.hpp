// SPDX-License-Identifier: Apache-2.0
// The end-of-run damage of every damageable bar, for the result file.
#pragma once

#include "recorders/records.hpp"
#include "solver/simulation.hpp"

namespace ldem {

/// The bars' damage in `sim`'s current state; empty without damage.
DamageRecord record_damage(const Simulation& sim);

}  // namespace ldem
