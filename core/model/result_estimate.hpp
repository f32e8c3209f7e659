// SPDX-License-Identifier: Apache-2.0
// The size of the result file a run writes, from the model and its step
// count alone: so that an output request that would fill a disk is refused
// before it runs, and `validate` can show it.
#pragma once

#include <cstdint>

#include "model/model.hpp"

namespace ldem {

/// Bytes of the records a run of `model` over `steps` steps writes (probes,
/// lines, energy series, snapshots, the lattice's cell map and, with damage,
/// the per-bar record), as stored uncompressed: an upper estimate of the
/// result file without HDF5's few KiB of metadata.
std::uint64_t estimate_result_bytes(const Model& model, std::uint64_t steps);

/// The step count validate() assumes before the stability limit is known:
/// dt = 0.5 L / (fastest v_P), below the limit of every lattice measured
/// (0.60-0.67 L / v_P for nu = 0.25-0.35), so the estimate errs large.
std::uint64_t estimate_steps(const Model& model);

}  // namespace ldem
