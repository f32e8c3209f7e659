// SPDX-License-Identifier: Apache-2.0
// Reads /derived of a result file back (layout: docs/derived.md).
#pragma once

#include <filesystem>

#include "analysis/derived_products.hpp"
#include "common/status.hpp"

namespace ldem {

/// The derived products stored in a finished result file. NaN values come
/// back as none. kNotFound when the file does not exist or has no /derived
/// (files written before it existed); kDataLoss when it is not a result file
/// or a dataset is missing or of the wrong shape. Messages name the file and
/// the object.
Result<DerivedProducts> read_derived(const std::filesystem::path& file);

}  // namespace ldem
