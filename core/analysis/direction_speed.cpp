// SPDX-License-Identifier: Apache-2.0
// v_P against direction (Fig. 6) from the travel-time table.
#include "analysis/direction_speed.hpp"

#include <algorithm>
#include <cmath>

namespace ldem {

Result<DirectionAnalysis> direction_speed(const ArrivalSummary& arrivals, std::string_view prefix) {
  if (arrivals.first_motion_phase != "P") {
    return Status(StatusCode::kFailedPrecondition,
                  "v_P against direction: the first motion is the " + arrivals.first_motion_phase +
                      " wave in this run, not P");
  }
  DirectionAnalysis out;
  out.prefix = std::string(prefix);
  out.theory_speed = arrivals.p_wave_speed;
  for (const ProbeArrivals& p : arrivals.probes) {
    if (p.probe.compare(0, prefix.size(), prefix) != 0 || !p.first_motion ||
        !(*p.first_motion > 0)) {
      continue;
    }
    DirectionSample s;
    s.probe = p.probe;
    s.phi_degrees = p.phi_degrees;
    s.distance = p.distance;
    s.travel_time = *p.first_motion;
    s.speed = p.distance / *p.first_motion;
    out.samples.push_back(std::move(s));
  }
  if (out.samples.size() < 2) {
    return Status(StatusCode::kFailedPrecondition,
                  "v_P against direction: needs at least two probes named " + out.prefix +
                      "* with a first-motion pick, found " + std::to_string(out.samples.size()));
  }
  for (const DirectionSample& s : out.samples) {
    out.mean_speed += s.speed / double(out.samples.size());
  }
  for (DirectionSample& s : out.samples) {
    s.normalised = s.speed / out.mean_speed;
    out.largest_deviation = std::max(out.largest_deviation, std::abs(s.normalised - 1));
  }
  return out;
}

}  // namespace ldem
