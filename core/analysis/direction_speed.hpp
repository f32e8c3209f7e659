// SPDX-License-Identifier: Apache-2.0
// The P speed against direction along an arc of receivers (the paper's
// Fig. 6): v_P = distance / first-motion travel time, normalised by its mean.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "analysis/arrival_summary.hpp"
#include "common/status.hpp"

namespace ldem {

/// Probes whose names start with this form the arc (examples/sim1.textproto:
/// arc_00 .. arc_45).
inline constexpr std::string_view kArcProbePrefix = "arc";

struct DirectionSample {
  std::string probe;
  double phi_degrees = 0;  // angle below the surface seen from the source
  double distance = 0;     // m
  double travel_time = 0;  // s: first motion
  double speed = 0;        // m/s: distance / travel_time
  double normalised = 0;   // speed / mean_speed
};

struct DirectionAnalysis {
  std::string prefix;
  std::vector<DirectionSample> samples;  // in the order of the probes
  double mean_speed = 0;                 // m/s
  double theory_speed = 0;               // m/s: v_P of the ground (Eq. 14)
  double largest_deviation = 0;          // max |normalised - 1|
};

/// v_P along the arc: every probe of `arrivals` whose name starts with
/// `prefix` and has a first-motion pick. kFailedPrecondition when fewer than two
/// such probes exist, or the first motion is not the P wave (S-wave-only runs).
/// Pure.
Result<DirectionAnalysis> direction_speed(const ArrivalSummary& arrivals,
                                          std::string_view prefix = kArcProbePrefix);

}  // namespace ldem
