// SPDX-License-Identifier: Apache-2.0
// The elongation of one bar, shared by the energy sum and the damage update so
// that both see the strain the force kernel sees.
#pragma once

#include <cmath>

namespace ldem {

/// e = l - L0 of a bar with undeformed vector X = (x0, x1, x2), |X| = l0, and
/// end displacement difference du. Nonlinear: (2 X.du + du.du) / (l + L0), which
/// keeps the digits of small strains; linearised: X.du / L0.
template <bool kNonlinear>
inline double elongation(double x0, double x1, double x2, double l0, double dux, double duy,
                         double duz) {
  if constexpr (kNonlinear) {
    const double dx = x0 + dux, dy = x1 + duy, dz = x2 + duz;
    const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
    return (2.0 * (x0 * dux + x1 * duy + x2 * duz) + (dux * dux + duy * duy + duz * duz)) /
           (l + l0);
  } else {
    return (x0 * dux + x1 * duy + x2 * duz) / l0;
  }
}

/// The strain e / L0 of the same bar, with one division.
template <bool kNonlinear>
inline double bar_strain(double x0, double x1, double x2, double l0, double dux, double duy,
                         double duz) {
  if constexpr (kNonlinear) {
    const double dx = x0 + dux, dy = x1 + duy, dz = x2 + duz;
    const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
    return (2.0 * (x0 * dux + x1 * duy + x2 * duz) + (dux * dux + duy * duy + duz * duz)) /
           ((l + l0) * l0);
  } else {
    return (x0 * dux + x1 * duy + x2 * duz) / (l0 * l0);
  }
}

}  // namespace ldem
