// SPDX-License-Identifier: Apache-2.0
// The reduction ratio of a barrier along a line probe (SPEC 2.7, Simulation 2,
// Eq. 20): r_uz(x') = max_t |u_z| with barrier / max_t |u_z| without. The
// command and the table are described in docs/compare.md.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "recorders/records.hpp"

namespace ldem {

/// How far apart (m) two runs' points may be and still count as the same point.
inline constexpr double kPointMatchTolerance = 1e-9;

/// The default half width (m) of the window |x'| <= w that normalises the
/// barrier's peak profile (the paper's Fig. 9b uses 5 m).
inline constexpr double kDefaultNormalisationWindow = 5.0;

/// max over samples of |u_z| at each point: out[p] = max_s |displacement[s * P + p][2]|
/// (m), 0 for a line without samples. kInvalidArgument when displacement does
/// not hold sample_count() * point_count() rows. Pure.
Result<std::vector<double>> peak_abs_uz(const LineRecord& line);

/// One point of the line.
struct ReductionRow {
  std::size_t point = 0;               // index along the line
  double x = 0;                        // m: the recorded node's x
  double x_prime = 0;                  // m: x - origin_x
  double x_prime_over_lambda_min = 0;  // 1
  double peak_baseline = 0;            // m: max_t |u_z| without the barrier
  double peak_barrier = 0;             // m: max_t |u_z| with the barrier
  std::optional<double> r_uz;          // peak_barrier / peak_baseline; none if peak_baseline == 0
  std::optional<double> normalised;    // peak_barrier / window_peak_barrier; none if that is none
};

/// Eq. 20 along one line, with what was used to compute it.
struct ReductionTable {
  std::string line;
  double origin_x = 0;           // m
  double lambda_min = 0;         // m
  double window_half_width = 0;  // m
  /// max of peak_barrier over the points with |x'| <= window_half_width (m);
  /// none when no point lies in the window or that maximum is 0.
  std::optional<double> window_peak_barrier;
  double baseline_duration = 0;  // s: last minus first sample time
  double barrier_duration = 0;   // s
  std::vector<ReductionRow> rows;
  /// For people: durations that differ, points without a ratio, an empty window.
  std::vector<std::string> warnings;
};

/// The reduction ratio r_uz = peak_barrier / peak_baseline at each point, with
/// x' = x - origin_x, x' / lambda_min and the barrier's peak profile normalised
/// by its maximum over |x'| <= window_half_width (Fig. 9b).
///
/// The two lines must be the same line: the same point count, the same
/// direction (first to last requested point) and positions within
/// kPointMatchTolerance, point by point; otherwise kInvalidArgument whose
/// message says what differs (for positions, the first point and both
/// positions). The sample times may differ (each run's peak is taken over its
/// own samples); durations that differ by more than one sample interval add a
/// warning. kInvalidArgument also for a line without points or samples, for
/// lambda_min not > 0, window_half_width < 0 or non-finite arguments. Pure.
Result<ReductionTable> reduction_ratio(const LineRecord& baseline, const LineRecord& barrier,
                                       double origin_x, double lambda_min,
                                       double window_half_width = kDefaultNormalisationWindow);

}  // namespace ldem
