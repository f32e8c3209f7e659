// SPDX-License-Identifier: Apache-2.0
// Checking a whole study before anything runs or is stored: the member
// count against the limit first, then the axes, the summaries, and every
// member's and reference's scenario through validate() (docs/studies.md).
#pragma once

#include <cstdint>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"
#include "study/study_expansion.hpp"
#include "study/summary_quantities.hpp"

namespace ldem {

/// What validate() says of one member's size: enough to plan.
struct MemberFacts {
  std::uint64_t nodes = 0, bars = 0;
  std::uint64_t steps = 0;  // validate()'s estimate (model/result_estimate.hpp), which errs large
};

struct CheckedStudy {
  StudyPlan plan;
  std::vector<SummaryQuantity> quantities;
  std::vector<MemberFacts> members;     // one per plan member
  std::vector<MemberFacts> references;  // one per realisation; empty without a reference
};

/// The most members whose problems check_study() lists before it stops.
inline constexpr int kMaxMembersReported = 20;

/// Checks `study` whole. A study of more than `max_members` members is
/// refused before anything is expanded. Then, each problem a FieldViolation
/// (kInvalidArgument with all of them): the study's name, the axes
/// (expand_study()), the summaries (check_summaries()), every member's
/// scenario (its values set, then validate(); the violation's field is the
/// member's field path and its reason names the member, its varied values
/// and, when an axis sets that field, the axis), the reference of every
/// realisation, and every line and probe a summary names in every member
/// and in the reference. Members are validated one at a time and not kept:
/// the cost is that of validate() per member, proportional to its cells.
/// Listing stops after kMaxMembersReported members with problems.
Result<CheckedStudy> check_study(const v1::Study& study,
                                 std::uint64_t max_members = kDefaultMaxStudyMembers);

}  // namespace ldem
