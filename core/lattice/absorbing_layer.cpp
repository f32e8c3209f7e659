// SPDX-License-Identifier: Apache-2.0
// A sponge of graded damping: a wave crossing it twice is attenuated by about
// exp(-peak_damping thickness / ((exponent + 1) v)), and the smooth grading
// keeps its own reflection small; what is left meets the face's dashpots.
#include "lattice/absorbing_layer.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace ldem {

AbsorbingLayerModel default_absorbing_layer(const MaterialModel& ground,
                                            double dominant_frequency) {
  // Chosen from a sweep of thickness (1 to 2 wavelengths), peak (6 to 15 f)
  // and exponent (1.5 to 3): a steeper or stronger profile reflects more at
  // its own gradient, a weaker one lets more through to the dashpots.
  AbsorbingLayerModel layer;
  layer.thickness = 1.5 * ground.p_wave_speed() / dominant_frequency;
  layer.peak_damping = 6 * dominant_frequency;
  layer.exponent = 2;
  return layer;
}

double absorbing_layer_alpha(const AbsorbingLayerModel& layer, double distance) {
  if (!(layer.thickness > 0) || distance >= layer.thickness) return 0;
  const double s = 1 - std::max(distance, 0.0) / layer.thickness;
  return layer.peak_damping * std::pow(s, layer.exponent);
}

void add_absorbing_layer(Lattice& lat, const Model& model) {
  const AbsorbingLayerModel& layer = model.absorbing_layer;
  if (!(layer.thickness > 0) || !(layer.peak_damping > 0)) return;
  bool any_absorbing = false;
  for (BoundaryKind kind : model.faces) any_absorbing |= kind == BoundaryKind::Absorbing;
  if (!any_absorbing) return;

  const LatticeGrid& g = lat.grid;
  const double l = lat.cell_size;
  lat.corners.layer_damping.assign(lat.corners.mass.size(), 0.0);
  lat.centres.layer_damping.assign(lat.centres.mass.size(), 0.0);
  const std::array<std::uint32_t, 3> n{g.nx, g.ny, g.nz};
  for (std::uint32_t k = 0; k < g.nz; ++k) {
    for (std::uint32_t j = 0; j < g.ny; ++j) {
      for (std::uint32_t i = 0; i < g.nx; ++i) {
        const MaterialModel* mat = model.cell_material_of(i, j, k);
        if (mat == nullptr) continue;
        const std::array<std::uint32_t, 3> c{i, j, k};
        // Profiles of several faces add up in the edges and corners of the box.
        double alpha = 0;
        for (int f = 0; f < 6; ++f) {
          const Face face = static_cast<Face>(f);
          if (model.boundary(face) != BoundaryKind::Absorbing) continue;
          const int a = face_axis(face);
          const double centre = (c[a] + 0.5) * l;
          const double distance = face_is_max(face) ? n[a] * l - centre : centre;
          alpha += absorbing_layer_alpha(layer, distance);
        }
        if (alpha == 0) continue;
        const double cell_mass = mat->density * l * l * l;
        lat.centres.layer_damping[g.centre_slot(i, j, k)] += alpha * cell_mass / 2;
        for (std::uint32_t o = 0; o < 8; ++o) {
          lat.corners
              .layer_damping[g.corner_slot(i + (o & 1), j + ((o >> 1) & 1), k + ((o >> 2) & 1))] +=
              alpha * cell_mass / 16;
        }
      }
    }
  }
}

}  // namespace ldem
