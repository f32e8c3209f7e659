// SPDX-License-Identifier: Apache-2.0
// The assembled lattice: per-bar stiffness and per-node mass and damping in
// flat arrays over the grid's slots (SPEC 2.1, Eq. 1-6).
#pragma once

#include <array>
#include <cstdint>
#include <stop_token>
#include <vector>

#include "lattice/aligned.hpp"
#include "lattice/lattice_grid.hpp"
#include "model/model.hpp"

namespace ldem {

/// The 14 bar families. A bar of a family starts at the node whose slot holds
/// its stiffness and ends at a fixed lattice offset from it:
/// edge bars corner -> corner + e_axis; centre bars centre -> centre + e_axis;
/// diagonal d (d = ox + 2 oy + 4 oz) centre (i,j,k) -> corner (i+ox, j+oy, k+oz).
enum BarFamily : int {
  kEdgeX = 0,
  kEdgeY,
  kEdgeZ,
  kCentreX,
  kCentreY,
  kCentreZ,
  kDiagonal0,
  kBarFamilyCount = kDiagonal0 + 8,
};

/// Per-node data of one node kind, indexed by slot. Ghost slots hold zeros.
struct NodeTable {
  AlignedVector<double> mass;     // kg
  AlignedVector<double> damping;  // N s/m: mass-proportional c = sum of alpha_cell * m_share
  /// N s/m: the absorbing layer's mass-proportional c, kept apart from the
  /// material's so that the ledger counts it as absorbed; empty when no layer.
  AlignedVector<double> layer_damping;
  std::array<AlignedVector<std::uint8_t>, 3> fixed;  // 1 where the DOF is held at zero
  /// The nodal dilatation term (docs/poisson.md), empty when no material has
  /// it: J, K_v V, the sum of the node's cell shares of (lambda - mu) times
  /// volume (like its mass); and w = 3 / (the node's number of diagonal bars),
  /// so that theta = w sum eps_b is the exact trace of a homogeneous strain in
  /// the interior and on faces.
  AlignedVector<double> dilatation_modulus;
  AlignedVector<double> dilatation_weight;
  /// Bit D set where the node's diagonal D (corner_diagonals / centre_diagonals
  /// order) exists: one byte to read instead of the 8 bars' stiffnesses.
  AlignedVector<std::uint8_t> diagonal_mask;
};

/// A Lysmer-Kuhlemeyer dashpot on one DOF of a corner node of an absorbing face.
struct Dashpot {
  std::uint32_t slot = 0;  // corner slot
  std::uint8_t axis = 0;
  double coefficient = 0;  // N s/m
};

/// The centre bar that crosses a symmetry face: in the mirrored full body it
/// joins a centre node to its mirror image, whose displacement is the node's
/// own with the normal component negated. Its elongation is then exactly
/// twice the normal displacement (also with nonlinear geometry), so in the
/// half body it is a spring on the normal DOF: F = -stiffness u_n, with
/// stiffness = 2 k of the bar, and half the bar's energy, stiffness u_n^2 / 2.
struct MirrorSpring {
  std::uint32_t slot = 0;  // centre slot
  std::uint8_t axis = 0;   // the face's normal
  double stiffness = 0;    // N/m
};

struct Lattice {
  LatticeGrid grid;
  Vec3 origin;
  double cell_size = 0;  // m
  NodeTable corners, centres;
  /// Axial stiffness E A / L0 of each bar as a multiple of its family's
  /// `reference_stiffness`, by family; edge families are indexed by corner
  /// slot, the others by centre slot; zero where no bar is. Stored as float
  /// for memory traffic; the shares of a homogeneous lattice (1, 1/2, 1/4)
  /// are exact, so only material interfaces round (to 6e-8 relative).
  std::array<AlignedVector<float>, kBarFamilyCount> stiffness;
  /// N/m: the full stiffness of a bar of each family in the ground material.
  std::array<double, kBarFamilyCount> reference_stiffness{};
  /// The bilinear law's strain thresholds eps_p and eps_r of each bar, indexed
  /// like `stiffness`; +infinity for bars that never damage (and empty slots).
  /// Empty arrays when no material has damage (SPEC 2.3).
  std::array<AlignedVector<float>, kBarFamilyCount> peak_strain, rupture_strain;
  bool has_damage() const { return !peak_strain[0].empty(); }
  bool has_dilatation() const { return !corners.dilatation_modulus.empty(); }
  std::vector<Dashpot> dashpots;
  /// Sorted by slot; the springs of centre row r are
  /// [mirror_spring_row_begin[r], mirror_spring_row_begin[r + 1]).
  std::vector<MirrorSpring> mirror_springs;
  std::vector<std::uint32_t> mirror_spring_row_begin;

  const NodeTable& nodes(NodeKind kind) const {
    return kind == NodeKind::Corner ? corners : centres;
  }
  Vec3 position(const NodeRef& n) const;
  /// The node (corner or centre) nearest p; p is clamped into the box first.
  NodeRef nearest_node(const Vec3& p) const;
  /// m: the bar vector from a family's start node to its end node.
  Vec3 bar_vector(int family) const;
  double total_mass() const;
  /// N/m: the stiffness of the bar of `family` stored at `slot`.
  double bar_stiffness(int family, std::size_t slot) const {
    return reference_stiffness[family] * static_cast<double>(stiffness[family][slot]);
  }
};

/// Assembles the lattice of a validated model: every quantity is a sum of
/// per-cell shares (SPEC 2.1), so boundaries and interfaces need no special case.
/// A stop requested through `stop` ends it between z layers of cells, with the
/// lattice incomplete (for a caller that no longer wants it).
Lattice assemble(const Model& model, std::stop_token stop = {});

/// Eq. 1-4: axial stiffness per unit length and modulus of the two bar kinds.
struct BarStiffnessFactors {
  double delta = 0, phi = 0;
  double longitudinal = 0;  // E A_n / L_n = longitudinal * E * L
  double diagonal = 0;      // E A_d / L_d = diagonal * E * L
};
BarStiffnessFactors bar_stiffness_factors(double poisson_ratio);
/// The factors of a material's lattice: Eq. 1-4, with the diagonals frozen at
/// their nu = 1/4 value (3/2) phi when the dilatation term is on (phi E = mu).
BarStiffnessFactors bar_stiffness_factors(const MaterialModel& material);

/// Alpha of c = alpha m for a material: 4 pi xi f_p (the true ratio), or 2 pi xi f_p
/// under the paper's Eq. 6 as printed (the model stores xi already halved then).
double mass_damping_alpha(const MaterialModel& material, double reference_frequency);

}  // namespace ldem
