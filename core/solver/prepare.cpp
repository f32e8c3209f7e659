// SPDX-License-Identifier: Apache-2.0
// prepare(): the lattice checks of a valid model (they need the assembled
// lattice, so they come after validate()), then the stability estimate and
// the time step, then the bar strengths.
#include "solver/prepare.hpp"

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <variant>

#include "lattice/bar_strength.hpp"
#include "model/field_text.hpp"
#include "model/result_estimate.hpp"
#include "solver/stable_step.hpp"

namespace ldem {
namespace {

// Steps beyond 2^53 cannot be counted exactly in a double time.
constexpr double kMaxSteps = 9007199254740992.0;
// Fewer steps than this cannot resolve a wave (a pulse needs tens of steps
// per period): a warning, since a test model may want just that.
constexpr std::uint64_t kFewestResolvingSteps = 20;

struct Findings {
  std::vector<FieldViolation> violations;
  std::vector<std::string> warnings;
  void add(std::string field, std::string reason) {
    violations.push_back({std::move(field), std::move(reason)});
  }
  void warn(std::string warning) { warnings.push_back(std::move(warning)); }
};

// What holds a DOF of a node at zero: a face or a constraint, by field path.
std::string held_by(const Model& model, const Lattice& lattice, const NodeRef& n, int axis) {
  if (n.kind == NodeKind::Corner) {
    const std::array<std::uint32_t, 3> at_node{n.i, n.j, n.k};
    const std::array<std::uint32_t, 3> count{lattice.grid.nx, lattice.grid.ny, lattice.grid.nz};
    for (int f = 0; f < 6; ++f) {
      const Face face = static_cast<Face>(f);
      const int normal = face_axis(face);
      if (at_node[normal] != (face_is_max(face) ? count[normal] : 0)) {
        continue;
      }
      const BoundaryKind kind = model.boundary(face);
      if (kind == BoundaryKind::Fixed || (kind == BoundaryKind::Symmetry && axis == normal)) {
        return std::string("boundaries.") + face_name(face) +
               (kind == BoundaryKind::Fixed ? " (fixed)" : " (symmetry)");
      }
    }
  }
  const Vec3 p = lattice.position(n);
  for (std::size_t c = 0; c < model.constraints.size(); ++c) {
    const ConstraintModel& m = model.constraints[c];
    if (m.fixed[axis] && (m.all_nodes || m.box.contains(p, 1e-9 * lattice.cell_size))) {
      return at("constraints", static_cast<int>(c));
    }
  }
  return "a boundary or constraint";
}

// The checks of the excitations and probes against the lattice.
void check_nodes(const Model& model, const Lattice& lattice, Findings& f) {
  std::map<std::pair<std::size_t, int>, int> driven;  // (slot + kind, axis) -> excitation
  for (std::size_t i = 0; i < model.excitations.size(); ++i) {
    const ExcitationModel& e = model.excitations[i];
    const std::string path = excitation_field(model, i);
    if (const auto* pd = std::get_if<PrescribedDisplacementTarget>(&e.target)) {
      const NodeRef n = lattice.nearest_node(pd->point);
      const int a = static_cast<int>(pd->axis);
      const std::size_t slot = lattice.grid.slot(n);
      const std::string node = std::string(n.kind == NodeKind::Corner ? "corner" : "centre") +
                               " node at " + vec(lattice.position(n));
      if (!(lattice.nodes(n.kind).mass[slot] > 0)) {
        f.add(path + ".prescribed_displacement.point",
              "its nearest node (" + node + ") belongs only to removed cells: it has no mass");
      } else if (lattice.nodes(n.kind).fixed[a][slot]) {
        f.add(path + ".prescribed_displacement.point",
              "its nearest node (" + node + ") has its " + kAxisNames[a] +
                  " displacement held at zero by " + held_by(model, lattice, n, a) +
                  ", so it cannot be prescribed");
      }
      const std::pair<std::size_t, int> key{slot * 2 + static_cast<std::size_t>(n.kind), a};
      if (const auto [it, fresh] = driven.emplace(key, static_cast<int>(i)); !fresh) {
        f.add(path + ".prescribed_displacement.point",
              "drives the same node (" + node + ") and axis as " +
                  excitation_field(model, std::size_t(it->second)));
      }
    } else if (const auto* pf = std::get_if<PointForceTarget>(&e.target)) {
      const NodeRef n = lattice.nearest_node(pf->point);
      const int a = static_cast<int>(pf->axis);
      if (!(lattice.nodes(n.kind).mass[lattice.grid.slot(n)] > 0)) {
        f.add(path + ".point_force.point", "its nearest node (at " + vec(lattice.position(n)) +
                                               ") belongs only to removed cells: it has no mass");
      } else if (lattice.nodes(n.kind).fixed[a][lattice.grid.slot(n)]) {
        f.warn(path + ": the point force acts along " + kAxisNames[a] + " on a node held by " +
               held_by(model, lattice, n, a) + ", so it does nothing");
      }
    }
  }
  // Probes on removed cells record a node that never moves.
  auto warn_if_massless = [&](const std::string& path, const Vec3& p) {
    const NodeRef n = lattice.nearest_node(p);
    if (!(lattice.nodes(n.kind).mass[lattice.grid.slot(n)] > 0)) {
      f.warn(path + ": the nearest node (at " + vec(lattice.position(n)) +
             ") belongs only to removed cells and never moves");
    }
  };
  for (std::size_t i = 0; i < model.outputs.probes.size(); ++i) {
    warn_if_massless(at("outputs.probes", int(i)), model.outputs.probes[i].point);
  }
  for (std::size_t i = 0; i < model.outputs.lines.size(); ++i) {
    const LineProbeModel& line = model.outputs.lines[i];
    int massless = 0;
    for (std::uint32_t k = 0; k < line.count; ++k) {
      const double w = double(k) / double(line.count - 1);
      const Vec3 p{line.start.x + w * (line.end.x - line.start.x),
                   line.start.y + w * (line.end.y - line.start.y),
                   line.start.z + w * (line.end.z - line.start.z)};
      const NodeRef n = lattice.nearest_node(p);
      massless += !(lattice.nodes(n.kind).mass[lattice.grid.slot(n)] > 0);
    }
    if (massless > 0) {
      f.warn(at("outputs.lines", int(i)) + ": " + std::to_string(massless) +
             " of its points are nodes of removed cells only, which never move");
    }
  }
}

}  // namespace

TimeStep time_step_for(const Model& model, double limit) {
  TimeStep t;
  t.limit = limit;
  t.dt = model.fixed_dt.value_or(model.safety_factor * limit);
  t.steps = static_cast<std::uint64_t>(std::ceil(model.end_time / t.dt - 1e-9));
  return t;
}

Result<Prepared> prepare(const Model& model, std::stop_token stop) {
  const auto cancelled = [] { return Status(StatusCode::kCancelled, "validation cancelled"); };
  Prepared p;
  p.lattice = assemble(model, stop);
  if (stop.stop_requested()) return cancelled();
  Findings f;
  check_nodes(model, p.lattice, f);
  const StabilityEstimate est = estimate_stability(p.lattice, 80, stop);
  if (est.cancelled) return cancelled();
  if (!std::isfinite(est.omega_max)) {
    f.add("materials", "the stability estimate overflowed (omega_max = " + num(est.omega_max) +
                           "): a material's stiffness or density is outside the range the "
                           "lattice's arithmetic holds");
    return Status::invalid_argument(std::move(f.violations));
  }
  if (!(est.dt_limit > 0) || !std::isfinite(est.dt_limit)) {
    f.add("constraints", "every degree of freedom is held at zero: nothing can move");
    return Status::invalid_argument(std::move(f.violations));
  }
  if (model.fixed_dt && *model.fixed_dt > est.dt_limit) {
    f.add("time.fixed_dt", sci(*model.fixed_dt) + " s exceeds the stability limit " +
                               sci(est.dt_limit) +
                               " s of this lattice (2 / omega_max); use a smaller step or "
                               "leave fixed_dt unset for safety_factor x the limit");
  }
  const double dt = model.fixed_dt.value_or(model.safety_factor * est.dt_limit);
  // (An end time of 0, which validate() refuses, is a model only prepared, never run.)
  if (model.end_time > 0 && model.end_time < dt) {
    f.add("time.end_time", num(model.end_time) +
                               " s is shorter than one time step (dt = " + sci(dt) +
                               " s): the run would record nothing; use a longer "
                               "end_time or smaller cells");
  } else if (model.end_time / dt > kMaxSteps) {
    f.add("time.end_time", num(model.end_time) + " s at dt = " + sci(dt) + " s needs " +
                               num(model.end_time / dt) + " steps; at most 2^53");
  }
  if (!f.violations.empty()) return Status::invalid_argument(std::move(f.violations));
  p.time_step = time_step_for(model, est.dt_limit);
  if (p.time_step.steps < kFewestResolvingSteps) {
    f.warn("time: only " + std::to_string(p.time_step.steps) + " time steps (dt = " + sci(dt) +
           " s) to end_time = " + num(model.end_time) +
           " s resolve no wave; a run has hundreds "
           "at least: use smaller cells (cell_size) or a longer end_time");
  }
  p.warnings = std::move(f.warnings);
  // After the estimate, which does not need them: the peak holds one or the other.
  assign_bar_strengths(model, p.lattice);
  return p;
}

ModelReport prepared_report(const Model& model, const Prepared& prepared) {
  ModelReport r = model.report;
  r.dt = prepared.time_step.dt;
  r.dt_limit = prepared.time_step.limit;
  r.steps = prepared.time_step.steps;
  r.result_estimate_bytes = estimate_result_bytes(model, r.steps);
  r.warnings.insert(r.warnings.end(), prepared.warnings.begin(), prepared.warnings.end());
  return r;
}

}  // namespace ldem
