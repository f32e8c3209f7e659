// SPDX-License-Identifier: Apache-2.0
// Warnings about values that are valid but implausible for ground and
// structures (issue 19): a unit slip (MPa typed as Pa, g/cm^3 as kg/m^3), a
// load whose strain the lattice cannot represent, probes the wave never
// reaches or that sit inside the absorbing layer. Each says what it looked
// at and what would be typical; none stops a run.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "model/conversion.hpp"

namespace ldem {
namespace {

// What typical values are, for the warnings' text.
constexpr const char* kTypicalModuli =
    "soft clay 2e6-2e7 Pa, sand 1e7-1e8, rock 1e9-1e11, concrete 3e10, steel 2.1e11";
constexpr const char* kTypicalDensities =
    "soils 1500-2200 kg/m^3, rock 2200-3000, concrete 2400, steel 7850";
constexpr const char* kTypicalSpeeds =
    "v_P of soils 150-2000 m/s, rock 2000-6000, concrete 3500-4500, steel 5900";

// Outside these the value is no soil, rock, concrete or steel (nor a
// geofoam barrier: EPS is 10-40 kg/m^3 with E of a few MPa).
constexpr double kLowestModulus = 1e5, kHighestModulus = 5e11;  // Pa
constexpr double kLowestDensity = 10, kHighestDensity = 12000;  // kg/m^3
constexpr double kLowestSpeed = 10, kHighestSpeed = 10000;      // m/s, of v_S and v_P
// Strains beyond this are not small: the lattice's bars stay geometrically
// nonlinear, but the materials' constants are small-strain ones.
constexpr double kSmallStrainLimit = 0.05;
// A load straining the ground this many times its rupture strain breaks the
// bars under it in the first steps: no softening is resolved.
constexpr double kStrengthOvershoot = 100;

void warn_material_ranges(Conversion& c, const std::vector<bool>& used) {
  for (std::size_t i = 0; i < c.model.materials.size(); ++i) {
    const MaterialModel& m = c.model.materials[i];
    if (!used[i]) continue;
    std::vector<std::string> problems;
    const double e = m.young_modulus, rho = m.density;
    if (e < kLowestModulus) {
      problems.push_back("young_modulus = " + num(e) + " Pa is below every geomaterial (" +
                         kTypicalModuli + "); if it is in MPa, " + num(e) +
                         " MPa = " + sci(e * 1e6) + " Pa");
    } else if (e > kHighestModulus) {
      problems.push_back("young_modulus = " + sci(e) + " Pa is stiffer than steel (" +
                         kTypicalModuli + ")");
    }
    if (rho < kLowestDensity) {
      problems.push_back("density = " + num(rho) + " kg/m^3 is lighter than any ground (" +
                         kTypicalDensities + "); if it is in t/m^3 or g/cm^3, " + num(rho) +
                         " t/m^3 = " + num(rho * 1000) + " kg/m^3");
    } else if (rho > kHighestDensity) {
      problems.push_back("density = " + num(rho) + " kg/m^3 is heavier than steel (" +
                         kTypicalDensities + ")");
    }
    const double v_p = m.p_wave_speed(), v_s = m.s_wave_speed();
    if (v_s < kLowestSpeed || v_p > kHighestSpeed) {
      problems.push_back("its waves travel at v_P = " + num(v_p) + " m/s, v_S = " + num(v_s) +
                         " m/s (" + kTypicalSpeeds + ")");
    }
    if (problems.empty()) continue;
    std::string text =
        at("materials", int(i)) + " (" + m.name + "): implausible for ground or a structure: ";
    for (std::size_t k = 0; k < problems.size(); ++k) text += (k > 0 ? "; " : "") + problems[k];
    c.warn(text);
  }
}

// The material of the cell holding `p` (clamped into the domain), nullptr
// when removed.
const MaterialModel* material_at(const Model& m, const Vec3& p) {
  const DomainModel& d = m.domain;
  auto index = [&](double x, double origin, std::uint32_t n) {
    const double i = std::floor((x - origin) / d.cell_size);
    return std::uint32_t(std::clamp(i, 0.0, double(n - 1)));
  };
  return m.cell_material_of(index(p.x, d.origin.x, d.nx), index(p.y, d.origin.y, d.ny),
                            index(p.z, d.origin.z, d.nz));
}

// Where an excitation acts: its node's point, or a pressure patch's centre
// on its face.
Vec3 load_point(const Model& m, const ExcitationModel& e) {
  if (const auto* d = std::get_if<PrescribedDisplacementTarget>(&e.target)) return d->point;
  if (const auto* f = std::get_if<PointForceTarget>(&e.target)) return f->point;
  const auto& p = std::get<PressureTarget>(e.target);
  const Box box = m.domain.box();
  Vec3 centre{(p.rectangle.min.x + p.rectangle.max.x) / 2,
              (p.rectangle.min.y + p.rectangle.max.y) / 2,
              (p.rectangle.min.z + p.rectangle.max.z) / 2};
  const int axis = face_axis(p.face);
  const double plane = face_is_max(p.face) ? box.max[axis] : box.min[axis];
  (axis == 0 ? centre.x : axis == 1 ? centre.y : centre.z) = plane;
  return centre;
}

// The largest |f(t)| of a time function (1 for the analytic ones).
double peak_factor(const TimeFunction& f) {
  if (const auto* t = std::get_if<Tabulated>(&f.kind())) {
    double peak = 0;
    for (const double v : t->values) peak = std::max(peak, std::abs(v));
    return peak;
  }
  return 1;
}

// The strain a load causes next to it, from the load and the ground's
// impedance: a pressure p gives a plane wave of strain p / M (M = rho v_P^2,
// the constrained modulus); a point force F spreads over the cell face around
// its node, F / (M L^2); a displacement A at frequency f gives particle
// velocity 2 pi f A and strain 2 pi f A / v_S, at most A / L at the node.
double estimated_strain(const Model& m, const ExcitationModel& e, const MaterialModel& ground) {
  const double amplitude = std::abs(e.amplitude) * peak_factor(e.time_function);
  const double modulus = ground.density * ground.p_wave_speed() * ground.p_wave_speed();
  const double l = m.domain.cell_size;
  if (std::holds_alternative<PressureTarget>(e.target)) return amplitude / modulus;
  if (std::holds_alternative<PointForceTarget>(e.target)) return amplitude / (modulus * l * l);
  const double at_node = amplitude / l;
  const auto f = e.time_function.highest_frequency();
  return f ? std::min(at_node, 2 * M_PI * *f * amplitude / ground.s_wave_speed()) : at_node;
}

// A Ricker wavelet whose delay is short of its peak frequency starts (at its
// stage's start) far from zero: a step the lattice rings with. Its value at
// t = 0 is 1e-8 of the peak with delay 1.5 / f, 1e-3 with 1 / f.
void warn_cut_rickers(Conversion& c) {
  for (std::size_t i = 0; i < c.model.excitations.size(); ++i) {
    const ExcitationModel& e = c.model.excitations[i];
    const auto* ricker = std::get_if<Ricker>(&e.time_function.kind());
    if (ricker == nullptr) continue;
    const double start = std::abs(e.time_function(0));
    if (start > 1e-3) {
      c.warn(excitation_field(c.model, i) + " (" + e.name + "): the Ricker wavelet starts at " +
             num(start) + " of its peak (delay " + num(ricker->delay) + " s at " +
             num(ricker->peak_frequency) +
             " Hz), a jump that excites every frequency; use a "
             "delay of at least 1.5 / f = " +
             num(1.5 / ricker->peak_frequency) + " s");
    }
  }
}

void warn_load_strains(Conversion& c) {
  for (std::size_t i = 0; i < c.model.excitations.size(); ++i) {
    const ExcitationModel& e = c.model.excitations[i];
    const MaterialModel* ground = material_at(c.model, load_point(c.model, e));
    if (ground == nullptr || !(ground->p_wave_speed() > 0)) continue;
    const double strain = estimated_strain(c.model, e, *ground);
    const std::string label = excitation_field(c.model, i) + " (" + e.name + ")";
    const std::string estimate = "its amplitude " + num(e.amplitude) + " strains the " +
                                 ground->name + " under it by about " + sci(strain);
    if (strain > kSmallStrainLimit) {
      c.warn(label + ": " + estimate + ", beyond small strains (" + num(kSmallStrainLimit) +
             "): the run is likely to go unstable or fold the lattice; check the amplitude's units "
             "(m, N or Pa)");
      continue;
    }
    if (!ground->damage) continue;
    const DamageModel& d = *ground->damage;
    const double peak_strain =
        std::sqrt(d.mean_fracture_energy / (ground->young_modulus * d.characteristic_length));
    // eps_r of the weaker family, as derive_report() shows it.
    double rupture = peak_strain;
    for (const ModelReport::Damage& r : c.model.report.damage) {
      if (r.material == ground->name) {
        rupture = std::min(r.rupture_strain_longitudinal, r.rupture_strain_diagonal);
      }
    }
    if (strain > kStrengthOvershoot * rupture) {
      c.warn(label + ": " + estimate + ", " + num(strain / rupture) +
             " times its rupture strain eps_r = " + sci(rupture) +
             ": the bars under the load break in the first steps and no softening is resolved; "
             "a load near eps_p M = " +
             num(peak_strain * ground->density * ground->p_wave_speed() * ground->p_wave_speed()) +
             " Pa is where damage starts");
    }
  }
}

// The earliest a P wave from any excitation reaches `p` (s): its stage start
// plus the straight-line distance at the fastest material's speed, a lower
// bound of any arrival.
double earliest_arrival(const Model& m, const Vec3& p, double fastest) {
  double earliest = INFINITY;
  for (const ExcitationModel& e : m.excitations) {
    const Vec3 s = load_point(m, e);
    const double distance = std::hypot(p.x - s.x, p.y - s.y, p.z - s.z);
    earliest = std::min(earliest, e.active_from + distance / fastest);
  }
  return earliest;
}

std::string name_list(const std::vector<std::string>& names) {
  std::string text;
  const std::size_t shown = std::min<std::size_t>(names.size(), 6);
  for (std::size_t k = 0; k < shown; ++k) text += (k > 0 ? ", " : "") + names[k];
  if (names.size() > shown) text += " and " + std::to_string(names.size() - shown) + " more";
  return text;
}

void warn_unreached_outputs(Conversion& c, const std::vector<bool>& used) {
  double fastest = 0;
  for (std::size_t i = 0; i < c.model.materials.size(); ++i) {
    if (used[i]) fastest = std::max(fastest, c.model.materials[i].p_wave_speed());
  }
  if (!(fastest > 0) || c.model.excitations.empty()) return;
  const double end = c.model.end_time;
  std::vector<std::string> probes;
  for (const PointProbeModel& p : c.model.outputs.probes) {
    if (earliest_arrival(c.model, p.point, fastest) > end) probes.push_back(p.name);
  }
  if (!probes.empty()) {
    c.warn("outputs.probes: no wave reaches " + name_list(probes) + " by end_time = " + num(end) +
           " s (a P wave at " + num(fastest) + " m/s travels " + num(fastest * end) +
           " m by then); use a longer end_time");
  }
  for (const LineProbeModel& line : c.model.outputs.lines) {
    std::uint32_t unreached = 0;
    for (std::uint32_t k = 0; k < line.count; ++k) {
      unreached += earliest_arrival(c.model, line.point(k), fastest) > end;
    }
    if (unreached > 0) {
      c.warn("outputs.lines (" + line.name + "): no wave reaches " + std::to_string(unreached) +
             " of its " + std::to_string(line.count) + " points by end_time = " + num(end) +
             " s; use a longer end_time");
    }
  }
}

// The distance from `p` into the absorbing layer: the nearest absorbing face
// closer than the layer's thickness, or nullopt.
std::optional<std::pair<Face, double>> inside_layer(const Model& m, const Vec3& p) {
  const Box box = m.domain.box();
  std::optional<std::pair<Face, double>> nearest;
  for (int f = 0; f < 6; ++f) {
    const Face face = static_cast<Face>(f);
    if (m.faces[f] != BoundaryKind::Absorbing) continue;
    const int axis = face_axis(face);
    const double d = face_is_max(face) ? box.max[axis] - p[axis] : p[axis] - box.min[axis];
    if (d < m.absorbing_layer.thickness && (!nearest || d < nearest->second)) nearest = {{face, d}};
  }
  return nearest;
}

void warn_absorbing_layer(Conversion& c) {
  const double thickness = c.model.absorbing_layer.thickness;
  if (!(thickness > 0)) return;
  const Vec3 extent = c.model.domain.extent();
  for (int axis = 0; axis < 3; ++axis) {
    double taken = 0;
    for (const Face face : {static_cast<Face>(2 * axis), static_cast<Face>(2 * axis + 1)}) {
      if (c.model.boundary(face) == BoundaryKind::Absorbing) taken += thickness;
    }
    if (taken > extent[axis] / 4) {
      c.warn(std::string("boundaries.absorbing_layer: the layer takes ") + num(taken) +
             " m of the domain's " + num(extent[axis]) + " m along " + kAxisNames[axis] + " (" +
             num(100 * taken / extent[axis]) +
             " %): waves there are damped, not free; enlarge the domain or set a thinner "
             "boundaries.absorbing_layer.thickness");
    }
  }
  std::vector<std::string> probes;
  for (const PointProbeModel& p : c.model.outputs.probes) {
    if (const auto in = inside_layer(c.model, p.point)) {
      probes.push_back(p.name + " (" + num(in->second) + " m from " + face_name(in->first) + ")");
    }
  }
  if (!probes.empty()) {
    c.warn("outputs.probes: " + name_list(probes) + " inside the absorbing layer (" +
           num(thickness) +
           " m thick), where the motion is damped; move them out or thin the layer");
  }
  for (const LineProbeModel& line : c.model.outputs.lines) {
    std::uint32_t inside = 0;
    for (std::uint32_t k = 0; k < line.count; ++k) {
      inside += inside_layer(c.model, line.point(k)).has_value();
    }
    if (inside > 0) {
      c.warn("outputs.lines (" + line.name + "): " + std::to_string(inside) + " of its " +
             std::to_string(line.count) + " points lie inside the absorbing layer (" +
             num(thickness) + " m thick), where the motion is damped");
    }
  }
}

}  // namespace

void warn_implausible(Conversion& c) {
  const std::vector<bool> used = used_materials(c.model);
  warn_material_ranges(c, used);
  warn_load_strains(c);
  warn_cut_rickers(c);
  warn_unreached_outputs(c, used);
  warn_absorbing_layer(c);
}

}  // namespace ldem
