// SPDX-License-Identifier: Apache-2.0
// The absorbing layer (SPEC 2.4): graded mass-proportional damping in the
// cells in front of the absorbing faces, ahead of their dashpots.
#pragma once

#include "lattice/lattice.hpp"
#include "model/model.hpp"

namespace ldem {

/// The layer a scenario gets when it names none (measured in
/// tests/core/lattice/absorbing_layer_test.cpp): thickness 1.5 P wavelengths of
/// `ground` at `dominant_frequency` (Hz, > 0), peak_damping 6 times that
/// frequency, exponent 2. It reflects 1.2 % of a normally incident P wave's
/// amplitude and under 1 % of a Rayleigh wave's at 20 cells per wavelength.
AbsorbingLayerModel default_absorbing_layer(const MaterialModel& ground, double dominant_frequency);

/// alpha (1/s) of a cell whose centre lies at `distance` (m) from an absorbing
/// face: peak_damping (1 - distance / thickness)^exponent inside the layer, 0
/// beyond it.
double absorbing_layer_alpha(const AbsorbingLayerModel& layer, double distance);

/// Fills `corners.layer_damping` and `centres.layer_damping` of an assembled
/// lattice with each cell's share alpha_cell m_share (the same shares as the
/// mass), alpha_cell summed over the absorbing faces the cell is near. Leaves
/// them empty when the model has no layer or no absorbing face.
void add_absorbing_layer(Lattice& lattice, const Model& model);

}  // namespace ldem
