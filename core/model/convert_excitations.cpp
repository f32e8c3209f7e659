// SPDX-License-Identifier: Apache-2.0
// The scenario's excitations and loading stages: time functions, targets,
// and each excitation's window in run time (SPEC 2.5).
#include "model/conversion.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>

#include "model/validate.hpp"

namespace ldem {
namespace {

std::optional<TimeFunction> check_time_function(Conversion& c, const std::string& path,
                                                const v1::TimeFunction& tf) {
  bool ok = true;
  switch (tf.kind_case()) {
    case v1::TimeFunction::kSineBurst: {
      const v1::SineBurst& f = tf.sine_burst();
      const std::string p = path + ".sine_burst";
      ok = c.positive(p + ".frequency", f.frequency()) && ok;
      const bool start_ok = c.non_negative(p + ".start_time", f.start_time());
      if (!std::isfinite(f.end_time())) {
        ok = c.finite_value(p + ".end_time", f.end_time()) && ok;
      } else if (start_ok && !(f.end_time() > f.start_time())) {
        c.add(p + ".end_time",
              "must be > start_time (t_a = " + num(f.start_time()) + "), got " + num(f.end_time()));
        ok = false;
      }
      ok = ok && start_ok;
      if (ok) {
        return TimeFunction(SineBurst{f.frequency(), f.start_time(), f.end_time()});
      }
      return std::nullopt;
    }
    case v1::TimeFunction::kParabolicPulse: {
      const v1::ParabolicPulse& f = tf.parabolic_pulse();
      const std::string p = path + ".parabolic_pulse";
      const bool start_ok = c.non_negative(p + ".start_time", f.start_time());
      if (!std::isfinite(f.end_time())) {
        ok = c.finite_value(p + ".end_time", f.end_time()) && ok;
      } else if (start_ok && !(f.end_time() > f.start_time())) {
        c.add(p + ".end_time",
              "must be > start_time (t0 = " + num(f.start_time()) + "), got " + num(f.end_time()));
        ok = false;
      }
      ok = ok && start_ok;
      if (ok) {
        return TimeFunction(ParabolicPulse{f.start_time(), f.end_time()});
      }
      return std::nullopt;
    }
    case v1::TimeFunction::kRicker: {
      const v1::Ricker& f = tf.ricker();
      const std::string p = path + ".ricker";
      ok = c.positive(p + ".peak_frequency", f.peak_frequency()) && ok;
      ok = c.finite_value(p + ".delay", f.delay()) && ok;
      if (ok) {
        return TimeFunction(Ricker{f.peak_frequency(), f.delay()});
      }
      return std::nullopt;
    }
    case v1::TimeFunction::kTabulated: {
      const v1::Tabulated& f = tf.tabulated();
      const std::string p = path + ".tabulated";
      if (f.times_size() < 2) {
        c.add(p + ".times", "needs at least 2 points, got " + std::to_string(f.times_size()));
        ok = false;
      }
      if (f.values_size() != f.times_size()) {
        c.add(p + ".values", "must have as many entries as times (" +
                                 std::to_string(f.times_size()) + "), got " +
                                 std::to_string(f.values_size()));
        ok = false;
      }
      for (int i = 0; i < f.times_size(); ++i) {
        const double t = f.times(i);
        if (!std::isfinite(t)) {
          c.add(at(p + ".times", i), "must be finite, got " + num(t));
          ok = false;
        } else if (i > 0 && std::isfinite(f.times(i - 1)) && !(t > f.times(i - 1))) {
          c.add(at(p + ".times", i), "times must be strictly increasing, got " + num(t) +
                                         " after " + num(f.times(i - 1)));
          ok = false;
        }
      }
      for (int i = 0; i < f.values_size(); ++i) {
        ok = c.finite_value(at(p + ".values", i), f.values(i)) && ok;
      }
      if (ok) {
        return TimeFunction(Tabulated{{f.times().begin(), f.times().end()},
                                      {f.values().begin(), f.values().end()}});
      }
      return std::nullopt;
    }
    case v1::TimeFunction::kConstant: {
      if (c.non_negative(path + ".constant.start_time", tf.constant().start_time())) {
        return TimeFunction(Constant{tf.constant().start_time()});
      }
      return std::nullopt;
    }
    case v1::TimeFunction::KIND_NOT_SET:
      break;
  }
  c.add(path, "must be set: one of sine_burst, parabolic_pulse, ricker, tabulated, constant");
  return std::nullopt;
}

void check_pressure(Conversion& c, const std::string& p, const v1::PressurePatch& pressure,
                    ExcitationModel& e) {
  std::optional<Face> face;
  switch (pressure.face()) {
    case v1::FACE_X_MIN:
      face = Face::XMin;
      break;
    case v1::FACE_X_MAX:
      face = Face::XMax;
      break;
    case v1::FACE_Y_MIN:
      face = Face::YMin;
      break;
    case v1::FACE_Y_MAX:
      face = Face::YMax;
      break;
    case v1::FACE_Z_MIN:
      face = Face::ZMin;
      break;
    case v1::FACE_Z_MAX:
      face = Face::ZMax;
      break;
    case v1::FACE_UNSPECIFIED:
      c.add(p + ".face", "must be set (FACE_X_MIN ... FACE_Z_MAX), got FACE_UNSPECIFIED");
      break;
    default:
      c.add(p + ".face", "unknown face value " + std::to_string(static_cast<int>(pressure.face())));
  }
  const Box rect = to_box(pressure.rectangle());
  PressureTarget target;
  target.rectangle = rect;
  if (face) {
    target.face = *face;
  }
  e.target = target;
  if (!pressure.has_rectangle()) {
    c.add(p + ".rectangle", "must be set");
    return;
  }
  if (!is_finite(rect.min) || !is_finite(rect.max)) {
    c.add(p + ".rectangle", "must be finite, got min " + vec(rect.min) + ", max " + vec(rect.max));
    return;
  }
  if (!face) {
    return;
  }
  // The coordinate normal to the face is ignored (scenario.proto).
  const int normal = face_axis(*face);
  const std::array<int, 2> in_plane{(normal + 1) % 3, (normal + 2) % 3};
  for (const int a : in_plane) {
    if (!(rect.min[a] <= rect.max[a])) {
      c.add(p + ".rectangle", std::string("min must be <= max on the face's axes, got ") +
                                  kAxisNames[a] + " from " + num(rect.min[a]) + " to " +
                                  num(rect.max[a]));
      return;
    }
  }
  if (!c.domain_ok) {
    return;
  }
  const Box box = c.model.domain.box();
  for (const int a : in_plane) {
    const double overlap = std::min(rect.max[a], box.max[a]) - std::max(rect.min[a], box.min[a]);
    if (!(overlap > 1e-9 * c.model.domain.cell_size)) {
      const int u = in_plane[0], w = in_plane[1];
      c.add(p + ".rectangle",
            std::string("does not overlap face ") + face_name(*face) + ": the rectangle spans " +
                kAxisNames[u] + " [" + num(rect.min[u]) + ", " + num(rect.max[u]) + "] x " +
                kAxisNames[w] + " [" + num(rect.min[w]) + ", " + num(rect.max[w]) + "], the face " +
                kAxisNames[u] + " [" + num(box.min[u]) + ", " + num(box.max[u]) + "] x " +
                kAxisNames[w] + " [" + num(box.min[w]) + ", " + num(box.max[w]) +
                "] (an overlap of positive area is needed)");
      return;
    }
  }
}

void check_excitation(Conversion& c, const std::string& path, const v1::Excitation& x,
                      std::uint32_t stage) {
  const StageModel& window = c.model.stages[stage];
  {
    ExcitationModel e;
    e.stage = stage;
    e.active_from = window.start_time;
    e.active_until =
        c.s.stages_size() > 0 ? window.end_time : std::numeric_limits<double>::infinity();
    c.short_text(path + ".name", x.name(), kMaxNameBytes);
    e.name = x.name();
    e.amplitude = x.amplitude();
    c.finite_value(path + ".amplitude", x.amplitude());
    const std::optional<TimeFunction> tf =
        check_time_function(c, path + ".time_function", x.time_function());
    if (tf) {
      e.time_function = *tf;
    }
    switch (x.target_case()) {
      case v1::Excitation::kPrescribedDisplacement: {
        const v1::PrescribedDisplacement& pd = x.prescribed_displacement();
        const std::string p = path + ".prescribed_displacement";
        PrescribedDisplacementTarget t;
        t.point = to_vec(pd.point());
        c.inside_domain(p + ".point", t.point);
        t.axis = c.axis(p + ".axis", pd.axis()).value_or(Axis::Z);
        if (pd.has_release_time()) {
          c.non_negative(p + ".release_time", pd.release_time());
          t.release_time = pd.release_time();
        } else if (tf) {
          t.release_time = tf->end_time();  // none for a Ricker wavelet or a constant
        }
        if (c.s.stages_size() > 0) {
          // Stage times are relative; a staged node is released at its stage's end at the latest.
          const double stage_length = window.end_time - window.start_time;
          t.release_time =
              window.start_time + std::min(t.release_time.value_or(stage_length), stage_length);
        }
        e.target = t;
        break;
      }
      case v1::Excitation::kPointForce: {
        const v1::PointForce& pf = x.point_force();
        const std::string p = path + ".point_force";
        PointForceTarget t;
        t.point = to_vec(pf.point());
        c.inside_domain(p + ".point", t.point);
        t.axis = c.axis(p + ".axis", pf.axis()).value_or(Axis::Z);
        e.target = t;
        break;
      }
      case v1::Excitation::kPressure:
        check_pressure(c, path + ".pressure", x.pressure(), e);
        break;
      case v1::Excitation::TARGET_NOT_SET:
        c.add(path + ".target",
              "must be set: one of prescribed_displacement, point_force, pressure");
        break;
    }
    c.model.excitations.push_back(std::move(e));
  }
}

}  // namespace

// with their windows in run time (SPEC 2.5).
void convert_excitations(Conversion& c) {
  if (c.s.stages_size() == 0) {
    c.model.stages.push_back({"", 0, std::numeric_limits<double>::infinity()});
    for (int i = 0; i < c.s.excitations_size(); ++i) {
      check_excitation(c, at("excitations", i), c.s.excitations(i), 0);
    }
    return;
  }
  if (c.s.excitations_size() > 0) {
    c.add("excitations", "must be empty when stages are given (" +
                             std::to_string(c.s.excitations_size()) +
                             " found): put them in the stage they belong to");
  }
  std::map<std::string, int> names;
  double start = 0;
  for (int i = 0; i < c.s.stages_size(); ++i) {
    const v1::Stage& st = c.s.stages(i);
    const std::string path = at("stages", i);
    if (st.name().empty()) {
      c.add(path + ".name", "must not be empty");
    } else if (c.short_text(path + ".name", st.name(), kMaxNameBytes) &&
               !is_identifier(st.name(), true)) {
      c.add(path + ".name", "must match [A-Za-z0-9_.-]+, got " + quoted(st.name()));
    } else if (const auto [it, fresh] = names.emplace(st.name(), i); !fresh) {
      c.add(path + ".name",
            "duplicates " + at("stages", it->second) + ".name " + quoted(st.name()));
    }
    const bool ok = c.positive(path + ".duration", st.duration());
    const double duration = ok ? st.duration() : 0;
    c.model.stages.push_back({st.name(), start, start + duration});
    for (int j = 0; j < st.excitations_size(); ++j) {
      check_excitation(c, at(path + ".excitations", j), st.excitations(j),
                       static_cast<std::uint32_t>(i));
    }
    start += duration;
  }
  c.stages_total = start;
}

void warn_idle_pressures(Conversion& c) {
  for (std::size_t i = 0; i < c.model.excitations.size(); ++i) {
    const auto* pr = std::get_if<PressureTarget>(&c.model.excitations[i].target);
    if (pr == nullptr) continue;
    const BoundaryKind kind = c.model.boundary(pr->face);
    if (kind == BoundaryKind::Fixed || kind == BoundaryKind::Symmetry) {
      c.warn(excitation_field(c.model, i) + ": pressure on face " + face_name(pr->face) +
             ", which is " + (kind == BoundaryKind::Fixed ? "fixed" : "a symmetry plane") +
             ": its nodes cannot move along the normal, so the load does nothing");
    }
  }
}

}  // namespace ldem
