// SPDX-License-Identifier: Apache-2.0
// Arrival times at every probe beside distance / velocity (Eq. 14-16), with
// the rules of docs/arrival-picking.md: the travel-time table of a run.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.hpp"
#include "model/model.hpp"

namespace ldem {

/// The fractions of the picking rules (docs/arrival-picking.md).
inline constexpr double kFirstMotionFraction = 0.02;
inline constexpr double kGroupArrivalFraction = 0.1;

/// One probe's history, as recorded or as read back from a result file.
struct ProbeHistoryView {
  std::string_view name;
  Vec3 position;                                        // m: the recorded node
  std::span<const double> time;                         // s, (n)
  std::span<const std::array<double, 3>> displacement;  // m, (n): u (x, y, z)
};

/// What was picked at one probe. Travel times are picks minus the same rule's
/// pick on the source's time function; none when the rule found nothing.
struct ProbeArrivals {
  std::string probe;
  Vec3 position;           // m
  double distance = 0;     // m: from the source point
  double phi_degrees = 0;  // angle below the surface seen from the source, in the x-z plane
  std::optional<double> first_motion;   // s: first motion of |u| (P, or S; see `phase`)
  std::optional<double> group_arrival;  // s: group arrival of u_z (Rayleigh at the surface)
  double theory_p = 0, theory_s = 0, theory_r = 0;  // s: distance / v_P, v_S, v_R
  /// first_motion / theory of the first-motion phase - 1; group_arrival /
  /// theory_r - 1 only for probes within one cell of a free top face (z max),
  /// where the group arrival is the Rayleigh wave's.
  std::optional<double> first_motion_error, group_arrival_error;
};

/// The travel-time table of a run.
struct ArrivalSummary {
  std::string source;  // the excitation the distances are measured from
  Vec3 source_point;   // m: its point (a pressure patch: the patch centre)
  /// "P", or "S" when x is held at every node (the S-wave-only variant): the
  /// phase the first motion is compared with.
  std::string first_motion_phase = "P";
  double p_wave_speed = 0, s_wave_speed = 0, rayleigh_speed = 0;  // m/s, of the ground
  double first_motion_fraction = kFirstMotionFraction;
  double group_arrival_fraction = kGroupArrivalFraction;
  double source_first_motion = 0;   // s: the first-motion rule on the source's function
  double source_group_arrival = 0;  // s: the group rule on the source's function
  std::vector<ProbeArrivals> probes;
};

/// The source point of an excitation: the node's point of a prescribed
/// displacement or point force, the centre of a pressure patch on its face.
Vec3 excitation_point(const Model& model, const ExcitationModel& excitation);

/// Picks the first motion of |u| and the group arrival of u_z at every probe,
/// with the model's first excitation as the source and the ground material's
/// speeds. In a staged run only the source's stage is used: its function is
/// shifted to the stage's start and the histories are cut to the stage. kFailedPrecondition when
/// the model has no excitation or its time function never moves (nothing to measure from);
/// kInvalidArgument, naming the probe, when a probe's times and displacement rows differ in number.
/// Pure.
Result<ArrivalSummary> summarise_arrivals(const Model& model,
                                          std::span<const ProbeHistoryView> probes);

}  // namespace ldem
