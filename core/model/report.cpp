// SPDX-License-Identifier: Apache-2.0
// Plain-text rendering of ModelReport; the numbers come from validate() and
// prepare().
#include "model/report.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace ldem {
namespace {

// printf into a std::string; the formats here are all literals.
[[gnu::format(printf, 2, 3)]] void append(std::string& out, const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  out += buf;
}

// The long-wave speeds of the material's lattice. The dilatation lattice is
// isotropic (the continuum's speeds); bars alone have cubic constants C11 =
// lambda + 2 mu, C12 = C44 = lambda, so the speeds depend on direction.
void append_lattice_speeds(std::string& out, const MaterialModel& m) {
  if (m.poisson_ratio == 0.25 || m.dilatation_lattice) {
    append(out, "        lattice: isotropic%s, the same speeds in every direction\n",
           m.has_dilatation() ? " (bars + nodal dilatation term)" : "");
    return;
  }
  const double nu = m.poisson_ratio, e = m.young_modulus, rho = m.density;
  const double lambda = e * nu / ((1 + nu) * (1 - 2 * nu)), mu = e / (2 * (1 + nu));
  const double c11 = lambda + 2 * mu, c12 = lambda, c44 = lambda;
  auto v = [rho](double c) { return std::sqrt(c / rho); };
  append(out,
         "        lattice (bars only, anisotropic): v_P = %.2f / %.2f / %.2f m/s along "
         "[100] / [110] / [111];\n"
         "          v_S = %.2f along [100], %.2f and %.2f along [110], %.2f along [111]\n",
         v(c11), v((c11 + c12 + 2 * c44) / 2), v((c11 + 2 * c12 + 4 * c44) / 3), v(c44), v(c44),
         v((c11 - c12) / 2), v((c11 - c12 + c44) / 3));
}

}  // namespace

std::string format_report(const Model& model) { return format_report(model, model.report); }

std::string format_report(const Model& model, const ModelReport& r) {
  const DomainModel& d = model.domain;
  std::string out;
  out += "scenario " + model.name + "\n";
  append(out, "  lattice:      %u x %u x %u cells of %g m = %llu cells, %llu nodes, %llu bars\n",
         d.nx, d.ny, d.nz, d.cell_size, static_cast<unsigned long long>(r.cells),
         static_cast<unsigned long long>(r.nodes), static_cast<unsigned long long>(r.bars));
  const Box box = d.box();
  append(out, "  domain:       x %g..%g m, y %g..%g m, z %g..%g m\n", box.min.x, box.max.x,
         box.min.y, box.max.y, box.min.z, box.max.z);
  append(out, "  memory:       %.1f MiB (estimate of the run's lattice and state)\n",
         static_cast<double>(r.memory_estimate_bytes) / (1024.0 * 1024.0));
  append(out, "  result:       %.1f MiB (estimate of the result file%s)\n",
         static_cast<double>(r.result_estimate_bytes) / (1024.0 * 1024.0),
         r.steps > 0 ? "" : ", from an estimated step count");
  if (model.fixed_dt) {
    append(out, "  time step:    dt = %.4e s (fixed), stability limit %.4e s (%.0f%% of it)\n",
           r.dt, r.dt_limit, r.dt_limit > 0 ? 100 * r.dt / r.dt_limit : 0.0);
  } else {
    append(out, "  time step:    dt = %.4e s = %g x the stability limit %.4e s\n", r.dt,
           model.safety_factor, r.dt_limit);
  }
  append(out, "  steps:        %llu to end_time %g s\n", static_cast<unsigned long long>(r.steps),
         model.end_time);
  out += "  materials:\n";
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const MaterialModel& m = model.materials[i];
    append(out, "    [%zu] ", i);
    out += m.name;
    append(out,
           ": E = %g Pa, nu = %g, rho = %g kg/m^3, damping ratio %g\n"
           "        v_P = %.2f m/s, v_S = %.2f m/s, v_R = %.2f m/s\n",
           m.young_modulus, m.poisson_ratio, m.density, m.damping_ratio, m.p_wave_speed(),
           m.s_wave_speed(), m.rayleigh_wave_speed());
    append_lattice_speeds(out, m);
  }
  if (r.highest_frequency > 0) {
    append(out, "  highest frequency: %g Hz\n", r.highest_frequency);
    append(out, "  lambda_min:   %.3f m (slowest v_R / highest frequency)\n", r.lambda_min);
    append(out, "  cells per wavelength: %.1f\n", r.cells_per_wavelength);
  } else {
    out += "  lambda_min:   not derived (no excitation with a known highest frequency)\n";
  }
  bool absorbing = false;
  for (BoundaryKind kind : model.faces) absorbing |= kind == BoundaryKind::Absorbing;
  if (absorbing) {
    const AbsorbingLayerModel& layer = model.absorbing_layer;
    if (layer.thickness > 0) {
      append(out,
             "  absorbing:    dashpots + damping layer %.3g m thick, peak %.3g 1/s, exponent %g\n",
             layer.thickness, layer.peak_damping, layer.exponent);
      // Where it is: what lies there is damped, not free.
      out += "                layer at";
      for (int f = 0; f < 6; ++f) {
        const Face face = static_cast<Face>(f);
        if (model.boundary(face) != BoundaryKind::Absorbing) continue;
        const int axis = face_axis(face);
        const double from = face_is_max(face) ? box.max[axis] - layer.thickness : box.min[axis];
        append(out, " %s (%s %g..%g m)", face_name(face),
               axis == 0   ? "x"
               : axis == 1 ? "y"
                           : "z",
               from, from + layer.thickness);
      }
      out += "\n";
    } else {
      out += "  absorbing:    dashpots only (no damping layer)\n";
    }
  }
  for (const ModelReport::Damage& dmg : r.damage) {
    out += "  damage of " + dmg.material + ":\n";
    append(out,
           "        d_eq = %.4g m, eps_p = %.4g (mean G_f), Weibull shape %.4g, scale %.4g N/m\n"
           "        eps_r = %.4g longitudinal (A*/A = %.3f), %.4g diagonal (A*/A = %.3f)\n",
           dmg.characteristic_length, dmg.peak_strain, dmg.weibull_shape, dmg.weibull_scale,
           dmg.rupture_strain_longitudinal, dmg.area_ratio_longitudinal,
           dmg.rupture_strain_diagonal, dmg.area_ratio_diagonal);
  }
  if (model.stages.size() > 1 || (model.stages.size() == 1 && !model.stages[0].name.empty())) {
    append(out, "  stages (%zu):\n", model.stages.size());
    for (const StageModel& st : model.stages) {
      append(out, "    - %s: %g..%g s\n", st.name.c_str(), st.start_time, st.end_time);
    }
  }
  if (r.warnings.empty()) {
    out += "  warnings:     none\n";
  } else {
    append(out, "  warnings (%zu):\n", r.warnings.size());
    for (const std::string& w : r.warnings) {
      out += "    - " + w + "\n";
    }
  }
  return out;
}

}  // namespace ldem
