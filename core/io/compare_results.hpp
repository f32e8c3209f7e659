// SPDX-License-Identifier: Apache-2.0
// The reduction ratio of two result files along a line (Eq. 20,
// docs/compare.md): what `ldemctl compare` and a study's reduction-ratio
// summary both compute, so that the two cannot differ.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "analysis/reduction_ratio.hpp"
#include "common/status.hpp"

namespace ldem {

struct CompareRequest {
  std::filesystem::path baseline;  // the run without the barrier
  std::filesystem::path barrier;   // the run with it
  std::string line = "surface";
  double origin_x = 25.0;            // m: x' = x - origin_x
  std::optional<double> lambda_min;  // m; none: the baseline's /model lambda_min
  double window_half_width = kDefaultNormalisationWindow;  // m
  NormalisationWindow window = NormalisationWindow::kBehind;
};

/// Reads the line of both files and their lattices, marks the points on or
/// inside the obstacle (the cells where the lattices differ; when the grids
/// differ nothing is marked and a warning says why) and computes
/// reduction_ratio(). Errors of the readers as they are; a failure of
/// reduction_ratio() prefixed with the two files and the line.
Result<ReductionTable> compare_results(const CompareRequest& request);

}  // namespace ldem
