// SPDX-License-Identifier: Apache-2.0
// What a result file holds, at a glance, with its derived products: for
// `ldemctl info` (docs/derived.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/derived_products.hpp"
#include "common/status.hpp"

namespace ldem {

struct LineOverview {
  std::string name;
  std::uint64_t points = 0;
};

struct ResultOverview {
  std::string scenario_name, software_version, created;
  double nodes = 0, bars = 0, steps = 0;                                                  // /model
  double dt = 0, end_time = 0, wall_seconds = 0, threads = 0, max_relative_residual = 0;  // /run
  std::vector<std::string> probes;
  std::vector<LineOverview> lines;
  std::vector<double> snapshot_times;  // s
  bool has_damage = false;             // a /damage group
  std::optional<DerivedProducts> derived;
  std::string derived_missing;  // why `derived` is none
};

/// Reads the overview of a finished result file. kNotFound when it does not
/// exist, kDataLoss when it is not a readable result file of format version 1;
/// a file without /derived (older) is not an error: `derived_missing` says so.
/// Messages name the file.
Result<ResultOverview> read_result_overview(const std::filesystem::path& file);

}  // namespace ldem
