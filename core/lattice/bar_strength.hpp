// SPDX-License-Identifier: Apache-2.0
// Per-bar strain thresholds of the bilinear bar law (SPEC 2.3, Eq. 7-12),
// from each damageable material's random field of fracture energy G_f.
#pragma once

#include <cstdint>
#include <optional>

#include "lattice/lattice.hpp"

namespace ldem {

/// What Eq. 7-12 derive for one material: eps_r = eps_p * rupture_factor,
/// with rupture_factor = d_eq (A*/A) (2 / L_i) for each bar kind.
struct BarDamageConstants {
  double area_ratio_longitudinal = 0, area_ratio_diagonal = 0;  // A*/A
  double rupture_factor_longitudinal = 0, rupture_factor_diagonal = 0;
};
BarDamageConstants bar_damage_constants(const MaterialModel& material, double characteristic_length,
                                        double cell_size);

/// A_i* (m^2) of a full bar of the family: 3/22 L^2 longitudinal (Eq. 10),
/// 4/22 L^2 diagonal (Eq. 11).
double fracture_area(int family, double cell_size);

/// The material whose damage law a bar follows: the one material of every
/// (non-removed) cell the bar belongs to, if that material has damage. Bars on
/// an interface between materials, and bars of elastic materials, have none.
std::optional<std::uint16_t> bar_damage_material(const Model& model, int family, std::uint32_t i,
                                                 std::uint32_t j, std::uint32_t k);

/// The lattice indices (i, j, k) of the start node of a family's bar at `slot`.
NodeRef bar_start(const LatticeGrid& grid, int family, std::size_t slot);

/// m: the bar's midpoint in the undeformed lattice.
Vec3 bar_midpoint(const Lattice& lattice, int family, const NodeRef& start);

/// Fills lattice.strengths for a model with a damageable material: for each
/// bar of such a material, G_f from the material's field at the bar midpoint,
/// eps_p = sqrt(G_f / (E d_eq)) and eps_r = eps_p * rupture_factor (at least
/// eps_p). Other bars and empty slots get +infinity: they never damage. The
/// values are the same for any thread count. Does nothing without damage.
void assign_bar_strengths(const Model& model, Lattice& lattice);

/// N/m: the G_f a bar realises with its stored eps_p (E d_eq eps_p^2); 0 for
/// bars that do not damage.
double realised_fracture_energy(const Model& model, const Lattice& lattice, int family,
                                std::size_t slot);

}  // namespace ldem
