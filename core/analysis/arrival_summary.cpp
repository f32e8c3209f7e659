// SPDX-License-Identifier: Apache-2.0
// The travel-time table: the picking rules of docs/arrival-picking.md applied
// to every probe, beside distance / velocity (Eq. 14-16).
#include "analysis/arrival_summary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include "analysis/arrival_picking.hpp"

namespace ldem {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

/// True when a constraint holds x at every node: only S waves propagate
/// (the S-wave-only variant of Simulation 1).
bool x_held_everywhere(const Model& model) {
  return std::any_of(model.constraints.begin(), model.constraints.end(),
                     [](const ConstraintModel& c) { return c.all_nodes && c.fixed[0]; });
}

/// Within one cell of the top face, when that face is free.
bool at_free_top(const Model& model, const Vec3& q) {
  return model.boundary(Face::ZMax) == BoundaryKind::Free &&
         model.domain.box().max.z - q.z <= model.domain.cell_size * (1 + 1e-9);
}

std::optional<double> relative_error(std::optional<double> measured, double theory) {
  if (!measured || !(theory > 0)) {
    return std::nullopt;
  }
  return *measured / theory - 1;
}

}  // namespace

Vec3 excitation_point(const Model& model, const ExcitationModel& excitation) {
  return std::visit(Overloaded{
                        [](const PrescribedDisplacementTarget& t) { return t.point; },
                        [](const PointForceTarget& t) { return t.point; },
                        [&model](const PressureTarget& t) {
                          // The patch clipped to the face, its centre on the face's plane.
                          const Box body = model.domain.box();
                          double c[3];
                          for (int a = 0; a < 3; ++a) {
                            const double lo = std::max(t.rectangle.min[a], body.min[a]);
                            const double hi = std::min(t.rectangle.max[a], body.max[a]);
                            c[a] = (lo + hi) / 2;
                          }
                          const int axis = face_axis(t.face);
                          c[axis] = face_is_max(t.face) ? body.max[axis] : body.min[axis];
                          return Vec3{c[0], c[1], c[2]};
                        },
                    },
                    excitation.target);
}

Result<ArrivalSummary> summarise_arrivals(const Model& model,
                                          std::span<const ProbeHistoryView> probes) {
  if (model.excitations.empty()) {
    return Status(StatusCode::kFailedPrecondition,
                  "arrival times: the model has no excitation to measure from");
  }
  const ExcitationModel& source = model.excitations.front();
  // The function runs from its stage's start (0 without stages).
  const double window = std::min(model.end_time, source.active_until) - source.active_from;
  std::optional<double> source_first =
      source_pick_time(source.time_function, window, PickRule::FirstMotion, kFirstMotionFraction);
  std::optional<double> source_group =
      source_pick_time(source.time_function, window, PickRule::GroupArrival, kGroupArrivalFraction);
  if (source_first && source_group) {
    *source_first += source.active_from;
    *source_group += source.active_from;
  }
  if (!source_first || !source_group) {
    return Status(StatusCode::kFailedPrecondition,
                  "arrival times: the time function of excitation " + source.name +
                      " does not move within the run (" + std::to_string(model.end_time) + " s)");
  }

  ArrivalSummary summary;
  summary.source = source.name;
  summary.source_point = excitation_point(model, source);
  summary.first_motion_phase = x_held_everywhere(model) ? "S" : "P";
  const MaterialModel& ground = model.materials.at(model.ground_material);
  summary.p_wave_speed = ground.p_wave_speed();
  summary.s_wave_speed = ground.s_wave_speed();
  summary.rayleigh_speed = ground.rayleigh_wave_speed();
  summary.source_first_motion = *source_first;
  summary.source_group_arrival = *source_group;

  const Vec3& o = summary.source_point;
  for (const ProbeHistoryView& probe : probes) {
    if (probe.time.size() != probe.displacement.size()) {
      return Status(StatusCode::kInvalidArgument,
                    "arrival times: probe " + std::string(probe.name) + " has " +
                        std::to_string(probe.time.size()) + " times and " +
                        std::to_string(probe.displacement.size()) + " displacement rows");
    }
    ProbeArrivals row;
    row.probe = std::string(probe.name);
    row.position = probe.position;
    const Vec3& q = probe.position;
    row.distance = std::hypot(q.x - o.x, q.y - o.y, q.z - o.z);
    row.phi_degrees =
        std::atan2(o.z - q.z, std::hypot(q.x - o.x, q.y - o.y)) * 180 / std::numbers::pi;
    // Only the source's stage: a later stage's loads would be picked as its waves.
    std::vector<double> time, magnitude, uz;
    for (std::size_t i = 0; i < probe.time.size(); ++i) {
      if (probe.time[i] >= source.active_from && probe.time[i] < source.active_until) {
        const auto& u = probe.displacement[i];
        time.push_back(probe.time[i]);
        magnitude.push_back(std::hypot(u[0], u[1], u[2]));
        uz.push_back(u[2]);
      }
    }
    if (const auto t = first_motion_time(time, magnitude, kFirstMotionFraction)) {
      row.first_motion = *t - *source_first;
    }
    if (const auto t = group_arrival_time(time, uz, kGroupArrivalFraction)) {
      row.group_arrival = *t - *source_group;
    }
    row.theory_p = row.distance / summary.p_wave_speed;
    row.theory_s = row.distance / summary.s_wave_speed;
    row.theory_r = row.distance / summary.rayleigh_speed;
    row.first_motion_error = relative_error(
        row.first_motion, summary.first_motion_phase == "S" ? row.theory_s : row.theory_p);
    // The Rayleigh wave travels along the free top face: only there is the
    // group arrival compared with distance / v_R.
    if (at_free_top(model, q)) {
      row.group_arrival_error = relative_error(row.group_arrival, row.theory_r);
    }
    summary.probes.push_back(std::move(row));
  }
  return summary;
}

}  // namespace ldem
