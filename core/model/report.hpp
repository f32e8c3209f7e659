// SPDX-License-Identifier: Apache-2.0
// A human-readable summary of a validated model's derived report (what
// `ldemctl validate` prints).
#pragma once

#include <string>

#include "model/model.hpp"

namespace ldem {

/// A multi-line summary of `model` for people: lattice counts (cells, nodes,
/// bars), the memory estimate in MiB, the time step and the stability limit,
/// the step count, wave speeds v_P, v_S, v_R per material, lambda_min, cells
/// per wavelength and the warnings. Ends with a newline. The layout is for
/// reading, not parsing; scripts should read the ModelReport fields.
std::string format_report(const Model& model);
/// The same with `report` in place of model.report (prepared_report()'s).
std::string format_report(const Model& model, const ModelReport& report);

}  // namespace ldem
