// SPDX-License-Identifier: Apache-2.0
// What a valid scenario derives for its report (SPEC 4): counts and the
// memory estimate from the grid, the damage constants of Eq. 7-13, lambda_min
// and cells per wavelength, and the warnings they give.
#include "model/conversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "lattice/bar_strength.hpp"
#include "lattice/fracture_energy_field.hpp"
#include "lattice/memory_estimate.hpp"
#include "model/result_estimate.hpp"
#include "model/validate.hpp"

namespace ldem {
namespace {

std::string format_ratio(double nu) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", nu);
  if (std::abs(std::strtod(buf, nullptr) - nu) > 1e-12) {
    std::snprintf(buf, sizeof buf, "%.6g", nu);
  }
  return buf;
}

// SPEC 4: print what Eq. 7-13 derive, and warn where eps_r <= eps_p (cells
// too large for the material: the softening branch vanishes).
void derive_damage_report(Conversion& c, const std::vector<bool>& used) {
  for (std::size_t i = 0; i < c.model.materials.size(); ++i) {
    const MaterialModel& m = c.model.materials[i];
    if (!m.damage || !used[i]) continue;
    const DamageModel& d = *m.damage;
    const BarDamageConstants k =
        bar_damage_constants(m, d.characteristic_length, c.model.domain.cell_size);
    const WeibullParameters w = weibull_from_mean_cv(d.mean_fracture_energy, d.fracture_energy_cv);
    ModelReport::Damage r;
    r.material = m.name;
    r.characteristic_length = d.characteristic_length;
    r.peak_strain = std::sqrt(d.mean_fracture_energy / (m.young_modulus * d.characteristic_length));
    r.rupture_strain_longitudinal = r.peak_strain * k.rupture_factor_longitudinal;
    r.rupture_strain_diagonal = r.peak_strain * k.rupture_factor_diagonal;
    r.area_ratio_longitudinal = k.area_ratio_longitudinal;
    r.area_ratio_diagonal = k.area_ratio_diagonal;
    r.weibull_shape = w.shape;
    r.weibull_scale = w.scale;
    const double worst = std::min(k.rupture_factor_longitudinal, k.rupture_factor_diagonal);
    if (worst <= 1) {
      c.warn(at("materials", int(i)) + " (" + m.name + "): eps_r <= eps_p (eps_r / eps_p = " +
             num(worst) + " = d_eq (A*/A) (2/L)): cells of " + num(c.model.domain.cell_size) +
             " m are too large for d_eq = " + num(d.characteristic_length) +
             " m; its bars break at eps_p with no softening and dissipate more than G_f A*");
    }
    c.model.report.damage.push_back(std::move(r));
  }
}

}  // namespace

void derive_report(Conversion& c) {
  ModelReport& r = c.model.report;
  const LatticeGrid g(c.model.domain.nx, c.model.domain.ny, c.model.domain.nz);
  r.cells = g.cell_count();
  r.nodes = g.node_count();
  r.bars = g.bar_count();
  bool damage = false, dilatation = false;
  for (const MaterialModel& m : c.model.materials) {
    damage |= m.damage.has_value();
    dilatation |= m.has_dilatation();
  }
  r.memory_estimate_bytes = estimate_state_bytes(g, damage, dilatation);
  r.result_estimate_bytes = estimate_result_bytes(c.model, estimate_steps(c.model));

  const std::vector<bool> used = used_materials(c.model);
  for (std::size_t i = 0; i < c.model.materials.size(); ++i) {
    const MaterialModel& m = c.model.materials[i];
    const std::string label = at("materials", static_cast<int>(i)) + " (" + m.name + ")";
    if (!used[i]) {
      c.warn(label + ": no cell is made of it");
    }
    const double nu = m.poisson_ratio;
    if (nu != 0.25 && !m.dilatation_lattice) {
      // SPEC 4: Eq. 1-4 give the right C11 and C12 but C44 / mu = 2 nu / (1 - 2 nu).
      const double shear = 2 * nu / (1 - 2 * nu);
      const double s_error = (std::sqrt(shear) - 1) * 100;
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "its shear modulus along the axes is %.2fx the continuum's (S waves %.0f%% "
                    "too %s)",
                    shear, std::abs(s_error), s_error > 0 ? "fast" : "slow");
      c.warn(label + ": nu = " + format_ratio(nu) +
             ": the bars-only lattice (poisson_model) is isotropic only for nu = 0.25; " + buf +
             "; the default dilatation lattice is isotropic for nu in [0, 0.45]");
    }
  }

  derive_damage_report(c, used);
  if (c.model.excitations.empty()) {
    c.warn("no excitations: nothing drives the model, which stays at rest");
  }
  double f_max = 0;
  for (const ExcitationModel& e : c.model.excitations) {
    f_max = std::max(f_max, e.time_function.highest_frequency().value_or(0));
  }
  r.highest_frequency = f_max;
  if (f_max > 0) {
    double v_r = std::numeric_limits<double>::infinity();
    std::string slowest;
    for (std::size_t i = 0; i < c.model.materials.size(); ++i) {
      if (used[i] && c.model.materials[i].rayleigh_wave_speed() < v_r) {
        v_r = c.model.materials[i].rayleigh_wave_speed();
        slowest = c.model.materials[i].name;
      }
    }
    r.lambda_min = v_r / f_max;
    r.cells_per_wavelength = r.lambda_min / c.model.domain.cell_size;
    if (r.cells_per_wavelength < kMinCellsPerWavelength) {
      c.warn("cells per wavelength = " + num(r.cells_per_wavelength) +
             " (lambda_min = " + num(r.lambda_min) + " m: v_R = " + num(v_r) + " m/s of " +
             slowest + " at " + num(f_max) + " Hz; cell_size = " + num(c.model.domain.cell_size) +
             " m) is below 8 (Aberg's rule): the shortest waves will be dispersed; use "
             "cell_size <= " +
             num(r.lambda_min / kMinCellsPerWavelength) + " m or a lower frequency");
    }
  } else if (!c.model.excitations.empty()) {
    c.warn(
        "highest frequency unknown: no excitation has a sine burst or a Ricker wavelet, so "
        "lambda_min and cells per wavelength are not derived");
  }
}

}  // namespace ldem
