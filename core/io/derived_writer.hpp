// SPDX-License-Identifier: Apache-2.0
// Writes a run's derived products as the /derived group of its result file
// (layout: docs/derived.md).
#pragma once

#include <hdf5.h>

#include "analysis/derived_products.hpp"
#include "common/status.hpp"

namespace ldem {

/// Creates /derived in the open `file` and writes `derived` into it. Missing
/// optional values are NaN. An excitation whose name cannot be an HDF5 group
/// name is stored as excitation_<index>. kUnavailable on HDF5 errors (naming the
/// object); the caller decides what becomes of the file.
Status write_derived(hid_t file, const DerivedProducts& derived);

}  // namespace ldem
