// SPDX-License-Identifier: Apache-2.0
// The numbers a study's summaries give per member: one per summary, one per
// position for a reduction ratio. Their order is the order of the columns of
// the study's table and of its datasets (docs/studies.md).
#pragma once

#include <string>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"

namespace ldem {

struct SummaryQuantity {
  std::string name;   // the summary's name, or <name>_at_<x'/lambda_min> for a reduction ratio
  std::string units;  // "m", "s", "J", "1"
  int summary = 0;    // index into study.summaries
  int position = -1;  // index into reduction_ratio.x_prime_over_lambda_min; -1 for others
};

/// The quantities of `study`'s summaries, in order.
std::vector<SummaryQuantity> summary_quantities(const v1::Study& study);

/// The summaries' own fields checked (names [A-Za-z0-9_-]+ and unique, and
/// the quantities' names too; a kind set; lines and probes named; bounds
/// ordered; positions finite; an energy term chosen; a reduction ratio only
/// with a reference): violations name `summaries[i]...`. Whether the lines
/// and probes exist is check_study()'s, on every member.
std::vector<FieldViolation> check_summaries(const v1::Study& study);

}  // namespace ldem
