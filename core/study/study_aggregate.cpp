// SPDX-License-Identifier: Apache-2.0
// Aggregation over realisations: members are point-major with the
// realisation fastest, so each point's realisations are one contiguous run.
#include "study/study_aggregate.hpp"

#include <span>
#include <string>

namespace ldem {

Result<StudyAggregate> aggregate_study(const StudyPlan& plan,
                                       const std::vector<SummaryQuantity>& quantities,
                                       const std::vector<std::vector<double>>& member_values) {
  if (member_values.size() != plan.members.size()) {
    return Status(StatusCode::kInvalidArgument,
                  "the study has " + std::to_string(plan.members.size()) + " members, got " +
                      std::to_string(member_values.size()) + " rows of summaries");
  }
  for (std::size_t m = 0; m < member_values.size(); ++m) {
    if (member_values[m].size() != quantities.size()) {
      return Status(StatusCode::kInvalidArgument, "member " + std::to_string(m) + " has " +
                                                      std::to_string(member_values[m].size()) +
                                                      " summary values, expected " +
                                                      std::to_string(quantities.size()));
    }
  }
  StudyAggregate aggregate;
  aggregate.quantities = quantities;
  aggregate.point_shape = plan.point_shape;
  aggregate.realisations = plan.realisations;
  const std::size_t r_count = plan.realisations;
  for (std::size_t q = 0; q < quantities.size(); ++q) {
    std::vector<double> values(member_values.size());
    for (std::size_t m = 0; m < member_values.size(); ++m) values[m] = member_values[m][q];
    std::vector<SampleStatistics> statistics;
    statistics.reserve(plan.point_count);
    for (std::size_t p = 0; p < plan.point_count; ++p) {
      statistics.push_back(
          sample_statistics(std::span<const double>(values).subspan(p * r_count, r_count)));
    }
    aggregate.values.push_back(std::move(values));
    aggregate.statistics.push_back(std::move(statistics));
  }
  return aggregate;
}

}  // namespace ldem
