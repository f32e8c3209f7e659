// SPDX-License-Identifier: Apache-2.0
// Hillerborg's bilinear bar law (SPEC 2.3, Eq. 7-12) in terms of the largest
// tensile strain kappa a bar has reached: linear to eps_p, linear softening to
// zero force at eps_r, broken beyond. Unloading and reloading in tension follow
// the secant to the origin; compression is linear elastic and never breaks.
// Requires 0 < eps_p <= eps_r.
#pragma once

namespace ldem {

/// E_secant / E_intact in tension after reaching kappa (the paper's damage
/// index): 1 up to eps_p, eps_p (eps_r - kappa) / (kappa (eps_r - eps_p))
/// while softening, 0 once broken.
/// (Every branch and comparison is evaluated and one result selected: with no
/// control flow, the loops over bars vectorise. A branch not taken may divide
/// by zero.)
inline double secant_ratio(double kappa, double eps_p, double eps_r) {
  const double softening = eps_p * (eps_r - kappa) / (kappa * (eps_r - eps_p));
  const bool elastic = kappa <= eps_p, broken = kappa >= eps_r;
  return elastic ? 1.0 : (broken ? 0.0 : softening);
}

/// Axial force per unit of k L0 (k = E A / L0, so the force is k L0 times
/// this) at strain eps once kappa = max(kappa_before, eps) has been reached.
inline double bar_stress_ratio(double eps, double kappa, double eps_p, double eps_r) {
  return eps <= 0 ? eps : secant_ratio(kappa, eps_p, eps_r) * eps;
}

/// dD/dkappa on the softening branch (per unit of k L0^2): eps_p eps_r / (2 (eps_r - eps_p)).
inline double softening_dissipation_slope(double eps_p, double eps_r) {
  return 0.5 * eps_p * eps_r / (eps_r - eps_p);
}

/// secant_ratio() and softening_dissipation_slope() from one division, for
/// the damage update's per-bar loop (divisions bound it). The slope is
/// finite wherever kappa > eps_p, the only place dissipated_ratio() uses it.
struct SofteningTerms {
  double secant_ratio, slope;
};
inline SofteningTerms softening_terms(double kappa, double eps_p, double eps_r) {
  const double inverse = 1.0 / (kappa * (eps_r - eps_p));
  const double softening = eps_p * (eps_r - kappa) * inverse;
  const bool elastic = kappa <= eps_p, broken = kappa >= eps_r;
  return {elastic ? 1.0 : (broken ? 0.0 : softening), 0.5 * eps_p * eps_r * kappa * inverse};
}

/// dissipated_ratio() below with its slope already computed (the damage
/// update evaluates it twice a bar with one division).
inline double dissipated_ratio(double kappa, double eps_p, double eps_r, double slope) {
  const double softening = slope * (kappa - eps_p);
  const bool elastic = kappa <= eps_p, broken = kappa >= eps_r;
  return broken ? 0.5 * eps_p * eps_r : (elastic ? 0.0 : softening);
}

/// Energy dissipated per unit of k L0^2 once kappa has been reached: the work
/// along the envelope minus the elastic energy left on the secant,
/// eps_p eps_r (kappa - eps_p) / (2 (eps_r - eps_p)) while softening, and
/// eps_p eps_r / 2 once broken, so a broken bar has dissipated exactly
/// k L0^2 eps_p eps_r / 2 = G_f A* (Eq. 7 and 12).
inline double dissipated_ratio(double kappa, double eps_p, double eps_r) {
  return dissipated_ratio(kappa, eps_p, eps_r, softening_dissipation_slope(eps_p, eps_r));
}

}  // namespace ldem
