// SPDX-License-Identifier: Apache-2.0
// A member's summaries, computed from its result file (and the reference's,
// for reduction ratios): the numbers a study aggregates (docs/studies.md).
#pragma once

#include <filesystem>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"
#include "model/model.hpp"
#include "study/summary_quantities.hpp"

namespace ldem {

/// One value per quantity of `quantities` (summary_quantities(study)), in
/// order, for the member whose validated model is `member` and whose result
/// file is `result`; `reference` is the reference's result file of the same
/// realisation (needed only by reduction ratios). A value that is undefined
/// (no pick, no ratio at that point, a position farther than half a point
/// spacing from the line's points, no point in a peak's x range) is NaN.
///
/// Peak displacement: max over samples and the selected points of |u| or
/// |u_c|. Reduction ratio: compare_results() (the code of `ldemctl
/// compare`, lambda_min from the reference, the default window) at the row
/// nearest each x'/lambda_min; NaN unless that row is clear of the obstacle.
/// Arrival time: summarise_arrivals() at the probe, the pick's time from
/// t = 0. Energy total: the series' last sample. Broken bars: those whose
/// midpoint lies in the box, bounds included.
/// Errors: the readers' (naming the file and what is missing).
Result<std::vector<double>> summarise_member(const v1::Study& study,
                                             const std::vector<SummaryQuantity>& quantities,
                                             const Model& member,
                                             const std::filesystem::path& result,
                                             const std::filesystem::path& reference);

}  // namespace ldem
