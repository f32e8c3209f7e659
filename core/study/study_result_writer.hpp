// SPDX-License-Identifier: Apache-2.0
// A study's result: one HDF5 file (the axes, the summaries as arrays over the
// axes and the realisations, their statistics) and the flat CSV table of the
// members, each written whole or not at all (docs/studies.md).
#pragma once

#include <filesystem>
#include <string>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"
#include "study/study_aggregate.hpp"
#include "study/study_expansion.hpp"

namespace ldem {

/// Writes the study result to `path` through `path`.partial (closed,
/// fsynced, renamed over `path`): / attributes format "ldem-study",
/// format_version 1, name, combine, realisations, members; /study/text (the
/// study in text format); /axes/<name> (the axis's values, float64 or
/// strings, attribute field_path and dimension); /axis_names; /members
/// (index, point, realisation, label); /summaries/<quantity> of shape
/// point_shape + (realisations,); /statistics/<quantity>/{count, mean, std,
/// cv, q05, q50, q95} of shape point_shape. kUnavailable naming the file on
/// failure; nothing is left at `path` then.
Status write_study_result(const std::filesystem::path& path, const v1::Study& study,
                          const StudyPlan& plan, const StudyAggregate& aggregate);

/// The flat table: a header `member,realisation,<axes>,<quantities>` and one
/// row per member; numbers with 17 significant digits, undefined ones empty.
std::string study_table_csv(const StudyPlan& plan, const StudyAggregate& aggregate);

}  // namespace ldem
