// SPDX-License-Identifier: Apache-2.0
// The members' summaries gathered into arrays over the axes and the
// realisations, and their statistics across realisations (docs/studies.md).
#pragma once

#include <cstdint>
#include <vector>

#include "common/status.hpp"
#include "study/sample_statistics.hpp"
#include "study/study_expansion.hpp"
#include "study/summary_quantities.hpp"

namespace ldem {

struct StudyAggregate {
  std::vector<SummaryQuantity> quantities;
  std::vector<std::size_t> point_shape;  // the plan's
  std::uint32_t realisations = 1;
  /// values[q][point * realisations + r]: row-major over point_shape, then
  /// the realisation (the plan's member order).
  std::vector<std::vector<double>> values;
  /// statistics[q][point], across the realisations of each point.
  std::vector<std::vector<SampleStatistics>> statistics;
};

/// Gathers `member_values` (one row per plan member, in plan order, one value
/// per quantity) and computes sample_statistics() per point. kInvalidArgument
/// when the rows do not match the plan's members or the quantities.
Result<StudyAggregate> aggregate_study(const StudyPlan& plan,
                                       const std::vector<SummaryQuantity>& quantities,
                                       const std::vector<std::vector<double>>& member_values);

}  // namespace ldem
