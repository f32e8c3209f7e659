// SPDX-License-Identifier: Apache-2.0
// Wave speeds of a material (Eq. 14-16).
#include <cmath>

#include "model/model.hpp"

namespace ldem {

double MaterialModel::p_wave_speed() const {
  const double nu = poisson_ratio;
  return std::sqrt(young_modulus * (1 - nu) / (density * (1 + nu) * (1 - 2 * nu)));  // Eq. 14
}

double MaterialModel::s_wave_speed() const {
  return std::sqrt(young_modulus / (2 * density * (1 + poisson_ratio)));  // Eq. 15
}

// The exact root of the Rayleigh equation (2 - x)^2 = 4 sqrt(1 - x k^2) sqrt(1 - x),
// x = (v_R / v_S)^2, k = v_S / v_P; Eq. 16 approximates it (SPEC section 4).
double MaterialModel::rayleigh_wave_speed() const {
  const double k2 = std::pow(s_wave_speed() / p_wave_speed(), 2);
  auto f = [k2](double x) { return (2 - x) * (2 - x) - 4 * std::sqrt((1 - x * k2) * (1 - x)); };
  double lo = 1e-6, hi = 1 - 1e-15;  // f(lo) < 0 < f(hi) for -1 < nu < 0.5
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return std::sqrt(0.5 * (lo + hi)) * s_wave_speed();
}

double MaterialModel::dilatation_modulus() const {
  if (!has_dilatation()) return 0;
  const double nu = poisson_ratio;
  // lambda - mu = E nu / ((1 + nu)(1 - 2 nu)) - E / (2 (1 + nu)).
  return young_modulus * (4 * nu - 1) / (2 * (1 + nu) * (1 - 2 * nu));
}

const char* face_name(Face face) {
  switch (face) {
    case Face::XMin:
      return "x_min";
    case Face::XMax:
      return "x_max";
    case Face::YMin:
      return "y_min";
    case Face::YMax:
      return "y_max";
    case Face::ZMin:
      return "z_min";
    case Face::ZMax:
      return "z_max";
  }
  return "?";
}

}  // namespace ldem
