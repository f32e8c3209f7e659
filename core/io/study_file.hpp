// SPDX-License-Identifier: Apache-2.0
// Study files (proto/ldem/v1/study.proto): text format or JSON, read with
// the scenario files' checks and errors (docs/studies.md).
#pragma once

#include <filesystem>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"

namespace ldem {

/// Reads and parses a study file, the format from its extension (as
/// scenario_format_for). Errors as load_scenario's: kNotFound, kUnavailable,
/// kInvalidArgument for a syntax or schema error (file, line, column). The
/// base scenario's `outputs.stations_file` is read relative to the study
/// file's directory and its receivers added to the base's probes.
Result<v1::Study> load_study(const std::filesystem::path& path);

}  // namespace ldem
