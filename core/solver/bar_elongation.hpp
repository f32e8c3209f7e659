// SPDX-License-Identifier: Apache-2.0
// The elongation and strain of one bar, for the energy sums, in the form the
// force kernel and the damage update (lattice_kernel.cpp, damage_update.cpp,
// lane by lane) compute it, so that all see the strain the forces see.
#pragma once

#include <cmath>

namespace ldem {

/// e = numerator / denominator for a bar with undeformed vector X = (x0, x1, x2),
/// |X| = l0, and end displacement difference du. Nonlinear: (l^2 - L0^2) /
/// (l + L0) with l^2 - L0^2 = 2 X.du + du.du = du.(X + d), d = X + du (the
/// kernel's form), which keeps the digits of small strains; linearised: X.du / L0.
struct ElongationParts {
  double numerator, denominator;
};

template <bool kNonlinear>
inline ElongationParts elongation_parts(double x0, double x1, double x2, double l0, double dux,
                                        double duy, double duz) {
  if constexpr (kNonlinear) {
    const double dx = x0 + dux, dy = x1 + duy, dz = x2 + duz;
    const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
    return {dux * (x0 + dx) + duy * (x1 + dy) + duz * (x2 + dz), l + l0};
  } else {
    return {x0 * dux + x1 * duy + x2 * duz, l0};
  }
}

/// e = l - L0 (m).
template <bool kNonlinear>
inline double elongation(double x0, double x1, double x2, double l0, double dux, double duy,
                         double duz) {
  const ElongationParts e = elongation_parts<kNonlinear>(x0, x1, x2, l0, dux, duy, duz);
  return e.numerator / e.denominator;
}

}  // namespace ldem
