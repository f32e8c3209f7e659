// SPDX-License-Identifier: Apache-2.0
// Computes a run's derived products from its records, once, before the result
// file is finished.
#pragma once

#include "analysis/derived_products.hpp"
#include "model/model.hpp"
#include "recorders/records.hpp"

namespace ldem {

/// Samples of each excitation's load over [0, end_time].
inline constexpr std::size_t kExcitationSamples = 2001;

/// The excitations' loads, the travel-time table of the point probes, v_P
/// against direction on the probes named arc*, and the f-k map of every line
/// probe. Never fails: a product that cannot be computed is left out with a
/// note saying why. Pure.
DerivedProducts derive_products(const Model& model, const RunRecords& records);

}  // namespace ldem
