// SPDX-License-Identifier: Apache-2.0
// Per-cell assembly (SPEC 2.1): a cell gives its full share to its 8
// diagonals, 1/4 to each of its 12 edges, 1/2 to each centre bar to a
// neighbour cell, rho L^3 / 2 of mass to its centre and rho L^3 / 16 to each
// corner. Boundary conditions become DOF masks, face dashpots and the absorbing
// layer's damping.
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "lattice/absorbing_layer.hpp"
#include "lattice/lattice.hpp"

namespace ldem {

BarStiffnessFactors bar_stiffness_factors(double poisson_ratio) {
  BarStiffnessFactors f;
  f.delta = 9 * poisson_ratio / (4 - 8 * poisson_ratio);  // Eq. 4
  f.phi = (9 + 8 * f.delta) / (18 + 24 * f.delta);        // Eq. 3
  f.longitudinal = f.phi;                                 // Eq. 1
  f.diagonal = 4 * f.delta / 3 * f.phi;                   // Eq. 2
  return f;
}

BarStiffnessFactors bar_stiffness_factors(const MaterialModel& material) {
  BarStiffnessFactors f = bar_stiffness_factors(material.poisson_ratio);
  if (material.has_dilatation()) {
    f.delta = 9.0 / 8;  // Eq. 4 at nu = 1/4
    f.diagonal = 1.5 * f.phi;
  }
  return f;
}

double mass_damping_alpha(const MaterialModel& material, double reference_frequency) {
  return 4 * std::numbers::pi * material.damping_ratio * reference_frequency;
}

Vec3 Lattice::position(const NodeRef& n) const {
  const double h = n.kind == NodeKind::Centre ? 0.5 : 0.0;
  return {origin.x + cell_size * (n.i + h), origin.y + cell_size * (n.j + h),
          origin.z + cell_size * (n.k + h)};
}

NodeRef Lattice::nearest_node(const Vec3& p) const {
  const std::array<std::uint32_t, 3> cells{grid.nx, grid.ny, grid.nz};
  NodeRef corner{NodeKind::Corner}, centre{NodeKind::Centre};
  std::array<std::uint32_t*, 3> ci{&corner.i, &corner.j, &corner.k};
  std::array<std::uint32_t*, 3> zi{&centre.i, &centre.j, &centre.k};
  for (int a = 0; a < 3; ++a) {
    const double s = std::clamp((p[a] - origin[a]) / cell_size, 0.0, double(cells[a]));
    *ci[a] = static_cast<std::uint32_t>(std::lround(s));
    *zi[a] = static_cast<std::uint32_t>(std::clamp(std::floor(s), 0.0, double(cells[a] - 1)));
  }
  auto dist2 = [&](const NodeRef& n) {
    const Vec3 q = position(n);
    return (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y) + (q.z - p.z) * (q.z - p.z);
  };
  // Ties go to the corner node, so the choice is reproducible.
  return dist2(centre) < dist2(corner) ? centre : corner;
}

Vec3 Lattice::bar_vector(int family) const {
  const double l = cell_size;
  switch (family) {
    case kEdgeX:
    case kCentreX:
      return {l, 0, 0};
    case kEdgeY:
    case kCentreY:
      return {0, l, 0};
    case kEdgeZ:
    case kCentreZ:
      return {0, 0, l};
    default: {
      const int d = family - kDiagonal0;
      return {l * ((d & 1) - 0.5), l * (((d >> 1) & 1) - 0.5), l * (((d >> 2) & 1) - 0.5)};
    }
  }
}

double Lattice::total_mass() const {
  double total = 0;
  for (double m : corners.mass) total += m;
  for (double m : centres.mass) total += m;
  return total;
}

namespace {

void resize_table(NodeTable& t, std::size_t slots) {
  t.mass.assign(slots, 0.0);
  t.damping.assign(slots, 0.0);
  for (auto& f : t.fixed) f.assign(slots, 0);
}

// Adds a cell's shares of stiffness, mass and damping.
void add_cell(Lattice& lat, const Model& model, std::uint32_t i, std::uint32_t j, std::uint32_t k,
              const MaterialModel& mat, double alpha) {
  const LatticeGrid& g = lat.grid;
  const double l = lat.cell_size;
  const BarStiffnessFactors f = bar_stiffness_factors(mat);
  // As multiples of the reference (ground) stiffness: 1 in the ground.
  const double k_longitudinal =
      f.longitudinal * mat.young_modulus * l / lat.reference_stiffness[kEdgeX];
  const double k_diagonal =
      f.diagonal * mat.young_modulus * l / lat.reference_stiffness[kDiagonal0];

  const std::size_t centre = g.centre_slot(i, j, k);
  for (int d = 0; d < 8; ++d) {
    lat.stiffness[kDiagonal0 + d][centre] += static_cast<float>(k_diagonal);
  }
  // The 12 edges: 4 per axis, each a quarter share.
  for (std::uint32_t b = 0; b < 2; ++b) {
    for (std::uint32_t a = 0; a < 2; ++a) {
      lat.stiffness[kEdgeX][g.corner_slot(i, j + a, k + b)] +=
          static_cast<float>(k_longitudinal / 4);
      lat.stiffness[kEdgeY][g.corner_slot(i + a, j, k + b)] +=
          static_cast<float>(k_longitudinal / 4);
      lat.stiffness[kEdgeZ][g.corner_slot(i + a, j + b, k)] +=
          static_cast<float>(k_longitudinal / 4);
    }
  }
  // Half of each centre bar to a neighbour cell (the neighbour adds the other
  // half); none to a removed neighbour, whose centre node is gone.
  const std::array<std::uint32_t, 3> n{g.nx, g.ny, g.nz};
  const std::array<std::uint32_t, 3> c{i, j, k};
  for (int axis = 0; axis < 3; ++axis) {
    std::array<std::uint32_t, 3> up = c, down = c;
    ++up[axis];
    --down[axis];
    if (c[axis] + 1 < n[axis] && model.cell_material_of(up[0], up[1], up[2]) != nullptr) {
      lat.stiffness[kCentreX + axis][centre] += static_cast<float>(k_longitudinal / 2);
    }
    if (c[axis] > 0 && model.cell_material_of(down[0], down[1], down[2]) != nullptr) {
      lat.stiffness[kCentreX + axis][g.centre_slot(down[0], down[1], down[2])] +=
          static_cast<float>(k_longitudinal / 2);
    }
  }
  const double cell_mass = mat.density * l * l * l;
  if (lat.has_dilatation()) {
    // Volume shares like the mass's: L^3 / 2 to the centre, L^3 / 16 to each corner.
    const double modulus_volume = mat.dilatation_modulus() * l * l * l;
    lat.centres.dilatation_modulus[centre] += modulus_volume / 2;
    lat.centres.dilatation_weight[centre] += 8;  // diagonal count, inverted in assemble()
    lat.centres.diagonal_mask[centre] = 0xFF;
    for (std::uint32_t o = 0; o < 8; ++o) {
      const std::size_t s = g.corner_slot(i + (o & 1), j + ((o >> 1) & 1), k + ((o >> 2) & 1));
      lat.corners.dilatation_modulus[s] += modulus_volume / 16;
      lat.corners.dilatation_weight[s] += 1;
      // The corner is end o of this cell's diagonal o, its diagonal o in its own order.
      lat.corners.diagonal_mask[s] |= std::uint8_t(1u << o);
    }
  }
  lat.centres.mass[centre] += cell_mass / 2;
  lat.centres.damping[centre] += alpha * cell_mass / 2;
  for (std::uint32_t o = 0; o < 8; ++o) {
    const std::size_t s = g.corner_slot(i + (o & 1), j + ((o >> 1) & 1), k + ((o >> 2) & 1));
    lat.corners.mass[s] += cell_mass / 16;
    lat.corners.damping[s] += alpha * cell_mass / 16;
  }
}

bool on_face(const LatticeGrid& g, Face face, std::uint32_t i, std::uint32_t j, std::uint32_t k) {
  const std::array<std::uint32_t, 3> c{i, j, k};
  const std::array<std::uint32_t, 3> n{g.nx, g.ny, g.nz};
  const int axis = face_axis(face);
  return c[axis] == (face_is_max(face) ? n[axis] : 0);
}

void apply_face_conditions(Lattice& lat, const Model& model) {
  const LatticeGrid& g = lat.grid;
  for (int f = 0; f < 6; ++f) {
    const Face face = static_cast<Face>(f);
    const BoundaryKind kind = model.boundary(face);
    if (kind != BoundaryKind::Fixed && kind != BoundaryKind::Symmetry) continue;
    const int normal = face_axis(face);
    // Only corner nodes lie on the faces; centre nodes are L/2 inside.
    for (std::uint32_t k = 0; k <= g.nz; ++k) {
      for (std::uint32_t j = 0; j <= g.ny; ++j) {
        for (std::uint32_t i = 0; i <= g.nx; ++i) {
          if (!on_face(g, face, i, j, k)) continue;
          const std::size_t s = g.corner_slot(i, j, k);
          for (int axis = 0; axis < 3; ++axis) {
            if (kind == BoundaryKind::Fixed || axis == normal) lat.corners.fixed[axis][s] = 1;
          }
        }
      }
    }
  }
}

// Lysmer-Kuhlemeyer: c_n = rho v_P A, c_t = rho v_S A per face cell, its area
// L^2 shared by its 4 corner nodes; summed per node and DOF.
void add_dashpots(Lattice& lat, const Model& model) {
  const LatticeGrid& g = lat.grid;
  const double quarter_area = lat.cell_size * lat.cell_size / 4;
  // Keyed by (slot, axis): only face nodes, so no array over the whole grid.
  std::map<std::pair<std::uint32_t, int>, double> coefficient;
  const std::array<std::uint32_t, 3> n{g.nx, g.ny, g.nz};
  for (int f = 0; f < 6; ++f) {
    const Face face = static_cast<Face>(f);
    if (model.boundary(face) != BoundaryKind::Absorbing) continue;
    const int normal = face_axis(face);
    const int u = (normal + 1) % 3, w = (normal + 2) % 3;
    for (std::uint32_t b = 0; b < n[w]; ++b) {
      for (std::uint32_t a = 0; a < n[u]; ++a) {
        std::array<std::uint32_t, 3> cell{};
        cell[normal] = face_is_max(face) ? n[normal] - 1 : 0;
        cell[u] = a;
        cell[w] = b;
        const MaterialModel* cell_mat = model.cell_material_of(cell[0], cell[1], cell[2]);
        if (cell_mat == nullptr) continue;  // a removed cell has no face to absorb on
        const MaterialModel& mat = *cell_mat;
        const double cp = mat.density * mat.p_wave_speed() * quarter_area;
        const double cs = mat.density * mat.s_wave_speed() * quarter_area;
        for (std::uint32_t o = 0; o < 4; ++o) {
          std::array<std::uint32_t, 3> node = cell;
          node[normal] = face_is_max(face) ? n[normal] : 0;
          node[u] += o & 1;
          node[w] += (o >> 1) & 1;
          const auto s = static_cast<std::uint32_t>(g.corner_slot(node[0], node[1], node[2]));
          for (int axis = 0; axis < 3; ++axis) coefficient[{s, axis}] += axis == normal ? cp : cs;
        }
      }
    }
  }
  for (const auto& [key, c] : coefficient) {
    const auto [slot, axis] = key;
    if (!lat.corners.fixed[axis][slot]) {
      lat.dashpots.push_back({slot, static_cast<std::uint8_t>(axis), c});
    }
  }
}

// One spring per centre node of the cell layer on a symmetry face.
void add_mirror_springs(Lattice& lat, const Model& model) {
  const LatticeGrid& g = lat.grid;
  const std::array<std::uint32_t, 3> n{g.nx, g.ny, g.nz};
  for (int f = 0; f < 6; ++f) {
    const Face face = static_cast<Face>(f);
    if (model.boundary(face) != BoundaryKind::Symmetry) continue;
    const int normal = face_axis(face);
    for (std::uint32_t k = 0; k < g.nz; ++k) {
      for (std::uint32_t j = 0; j < g.ny; ++j) {
        for (std::uint32_t i = 0; i < g.nx; ++i) {
          const std::array<std::uint32_t, 3> c{i, j, k};
          if (c[normal] != (face_is_max(face) ? n[normal] - 1 : 0)) continue;
          const MaterialModel* cell_mat = model.cell_material_of(i, j, k);
          if (cell_mat == nullptr) continue;
          const MaterialModel& mat = *cell_mat;
          const double k_bar = bar_stiffness_factors(mat.poisson_ratio).longitudinal *
                               mat.young_modulus * lat.cell_size;
          const std::size_t slot = g.centre_slot(i, j, k);
          if (lat.centres.fixed[normal][slot]) continue;
          lat.mirror_springs.push_back(
              {static_cast<std::uint32_t>(slot), static_cast<std::uint8_t>(normal), 2 * k_bar});
        }
      }
    }
  }
  std::stable_sort(lat.mirror_springs.begin(), lat.mirror_springs.end(),
                   [](const MirrorSpring& a, const MirrorSpring& b) { return a.slot < b.slot; });
  lat.mirror_spring_row_begin.assign(g.centre_rows() + 1, 0);
  for (const MirrorSpring& m : lat.mirror_springs)
    ++lat.mirror_spring_row_begin[m.slot / g.row_stride + 1];
  for (std::size_t r = 0; r < g.centre_rows(); ++r) {
    lat.mirror_spring_row_begin[r + 1] += lat.mirror_spring_row_begin[r];
  }
}

void apply_constraints(Lattice& lat, const Model& model) {
  const LatticeGrid& g = lat.grid;
  const double tol = 1e-9 * lat.cell_size;
  for (const ConstraintModel& c : model.constraints) {
    for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
      NodeTable& table = kind == NodeKind::Corner ? lat.corners : lat.centres;
      const std::uint32_t extra = kind == NodeKind::Corner ? 1 : 0;
      for (std::uint32_t k = 0; k < g.nz + extra; ++k) {
        for (std::uint32_t j = 0; j < g.ny + extra; ++j) {
          for (std::uint32_t i = 0; i < g.nx + extra; ++i) {
            const NodeRef ref{kind, i, j, k};
            if (!c.all_nodes && !c.box.contains(lat.position(ref), tol)) continue;
            for (int axis = 0; axis < 3; ++axis) {
              if (c.fixed[axis]) table.fixed[axis][g.slot(ref)] = 1;
            }
          }
        }
      }
    }
  }
}

}  // namespace

Lattice assemble(const Model& model, std::stop_token stop) {
  Lattice lat;
  const DomainModel& d = model.domain;
  lat.grid = LatticeGrid(d.nx, d.ny, d.nz);
  lat.origin = d.origin;
  lat.cell_size = d.cell_size;
  resize_table(lat.corners, lat.grid.corner_slots());
  resize_table(lat.centres, lat.grid.centre_slots());
  for (int f = 0; f < kBarFamilyCount; ++f) {
    lat.stiffness[f].assign(f <= kEdgeZ ? lat.grid.corner_slots() : lat.grid.centre_slots(), 0.0f);
  }
  const MaterialModel& ground = model.materials[model.ground_material];
  const BarStiffnessFactors gf = bar_stiffness_factors(ground);
  const bool dilatation = std::any_of(model.materials.begin(), model.materials.end(),
                                      [](const MaterialModel& m) { return m.has_dilatation(); });
  if (dilatation) {
    for (NodeTable* t : {&lat.corners, &lat.centres}) {
      t->dilatation_modulus.assign(t->mass.size(), 0.0);
      t->dilatation_weight.assign(t->mass.size(), 0.0);
      t->diagonal_mask.assign(t->mass.size(), 0);
    }
  }
  for (int f = 0; f < kBarFamilyCount; ++f) {
    lat.reference_stiffness[f] =
        (f < kDiagonal0 ? gf.longitudinal : gf.diagonal) * ground.young_modulus * d.cell_size;
  }
  std::vector<double> alpha(model.materials.size());
  for (std::size_t m = 0; m < model.materials.size(); ++m) {
    alpha[m] = mass_damping_alpha(model.materials[m], model.reference_frequency);
  }
  for (std::uint32_t k = 0; k < d.nz; ++k) {
    if (stop.stop_requested()) return lat;  // incomplete: the caller sees the stop
    for (std::uint32_t j = 0; j < d.ny; ++j) {
      for (std::uint32_t i = 0; i < d.nx; ++i) {
        const std::uint16_t m = model.cell_material[model.cell_index(i, j, k)];
        if (m == kRemovedCell) continue;
        add_cell(lat, model, i, j, k, model.materials[m], alpha[m]);
      }
    }
  }
  if (dilatation) {
    for (NodeTable* t : {&lat.corners, &lat.centres}) {
      for (double& w : t->dilatation_weight) w = w > 0 ? 3 / w : 0.0;
    }
  }
  apply_face_conditions(lat, model);
  apply_constraints(lat, model);
  add_dashpots(lat, model);
  add_absorbing_layer(lat, model);
  add_mirror_springs(lat, model);
  return lat;
}

}  // namespace ldem
