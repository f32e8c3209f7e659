// SPDX-License-Identifier: Apache-2.0
// A study's members: its axes' values combined (full product or zipped),
// each combination copied over the realisations with their seeds, and the
// scenario of each member and of the reference (docs/studies.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"
#include "study/field_path.hpp"

namespace ldem {

/// The most members a study may have unless the caller says otherwise.
inline constexpr std::uint64_t kDefaultMaxStudyMembers = 10000;

/// One parameter axis, its path parsed and its values listed.
struct StudyAxis {
  std::string name;
  FieldPath path;
  std::vector<v1::FieldValue> values;        // the axis's coordinates, as the study gives them
  std::vector<v1::FieldValue> field_values;  // what the field is set to (offset + scale * value)
};

/// One member: a combination of axis values (a point) and a realisation.
struct StudyMember {
  std::size_t index = 0;                 // in plan order: point-major, realisation fastest
  std::size_t point = 0;                 // which combination of axis values
  std::vector<std::size_t> value_index;  // per axis: which of its values
  std::uint32_t realisation = 0;
};

struct StudyPlan {
  std::vector<StudyAxis> axes;
  bool zip = false;
  std::uint32_t realisations = 1;
  /// The points' array shape: each axis's length (product), the common length
  /// (zip), or empty without axes (one point).
  std::vector<std::size_t> point_shape;
  std::size_t point_count = 1;
  std::vector<StudyMember> members;
};

/// The number of members `study` expands to, from the axes' lengths alone
/// (nothing is expanded): so that an oversized study is refused first.
/// kInvalidArgument, naming the axis, for an axis without values, a range
/// whose count is 0, or zipped axes of different lengths.
Result<std::uint64_t> count_members(const v1::Study& study);

/// The plan of `study`: every axis checked (a name [A-Za-z0-9_-]+ and unique,
/// its field path parsed, values present and of one kind, ranges finite, log
/// ranges positive, scale and offset only on numbers) and the members listed.
/// A study of more than `max_members` members is refused (kInvalidArgument
/// on `axes`, with the count) before any value is listed. Every problem is a
/// FieldViolation naming the axis (`axes[1].log.start`).
Result<StudyPlan> expand_study(const v1::Study& study,
                               std::uint64_t max_members = kDefaultMaxStudyMembers);

/// Seeds of realisation r: every material with damage gets its base seed + r
/// (modulo 2^64).
void apply_realisation_seeds(v1::Scenario& scenario, std::uint32_t realisation);

/// The member's scenario: the base with its axis values set and its
/// realisation's seeds, named <base name>.m<index>. kInvalidArgument naming
/// the axis, the value and the field path when a value cannot be set.
Result<v1::Scenario> member_scenario(const v1::Study& study, const StudyPlan& plan,
                                     const StudyMember& member);

/// The reference's scenario for a realisation: the base with the reference's
/// settings and removals and the realisation's seeds, named
/// <base name>.reference.r<realisation>. kInvalidArgument naming
/// `reference.settings[i]` or `reference.removals[i]` and why.
Result<v1::Scenario> reference_scenario(const v1::Study& study, std::uint32_t realisation);

/// What a member varies, for people: `depth=2.5 width=0.5 realisation=3`
/// (the realisation only when the study has more than one).
std::string member_label(const StudyPlan& plan, const StudyMember& member);

}  // namespace ldem
