// SPDX-License-Identifier: Apache-2.0
// The internal forces of a lattice computed the plain way, bar by bar (what
// LAMMPS' single() is to its compute()): for every bar, its two end nodes
// from the lattice coordinates, its length, the force k (l - L0) along it (k
// the secant stiffness in tension when damaged), added to both ends; then the
// mirror springs. No rows, no ghosts, no shared helpers with the kernel: only
// the lattice's data (stiffness, tension ratios, springs) and the grid's slot
// numbering, so that the kernel can be checked against it (lattice_kernel_test).
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "lattice/lattice.hpp"
#include "solver/state.hpp"

namespace ldem::testing {

/// Per slot of each node kind: the force (N) and the sum of the magnitudes of
/// the bar and spring forces at the node (the scale of its round-off).
struct ReferenceForces {
  std::vector<std::array<double, 3>> corner, centre;
  std::vector<double> corner_scale, centre_scale;
};

inline ReferenceForces reference_internal_forces(const Lattice& lattice, const State& state,
                                                 Geometry geometry) {
  const LatticeGrid& g = lattice.grid;
  ReferenceForces out;
  out.corner.assign(g.corner_slots(), {0, 0, 0});
  out.centre.assign(g.centre_slots(), {0, 0, 0});
  out.corner_scale.assign(g.corner_slots(), 0);
  out.centre_scale.assign(g.centre_slots(), 0);
  auto force_at = [&](NodeKind kind, std::size_t slot) -> std::array<double, 3>& {
    return kind == NodeKind::Corner ? out.corner[slot] : out.centre[slot];
  };
  auto scale_at = [&](NodeKind kind, std::size_t slot) -> double& {
    return kind == NodeKind::Corner ? out.corner_scale[slot] : out.centre_scale[slot];
  };
  auto exists = [&](const NodeRef& n) {
    const std::uint32_t extra = n.kind == NodeKind::Corner ? 1 : 0;
    return n.i < g.nx + extra && n.j < g.ny + extra && n.k < g.nz + extra;
  };
  auto position = [&](const NodeRef& n) {
    const double h = n.kind == NodeKind::Centre ? 0.5 : 0.0;
    return std::array<double, 3>{lattice.origin.x + lattice.cell_size * (n.i + h),
                                 lattice.origin.y + lattice.cell_size * (n.j + h),
                                 lattice.origin.z + lattice.cell_size * (n.k + h)};
  };
  // lattice.hpp: edges corner -> corner + e_axis, centre bars centre ->
  // centre + e_axis, diagonal d centre (i,j,k) -> corner (i+ox, j+oy, k+oz).
  for (int family = 0; family < kBarFamilyCount; ++family) {
    const bool edge = family <= kEdgeZ, diagonal = family >= kDiagonal0;
    const NodeKind from = edge ? NodeKind::Corner : NodeKind::Centre;
    const NodeKind to = edge || diagonal ? NodeKind::Corner : NodeKind::Centre;
    std::array<std::uint32_t, 3> offset{0, 0, 0};
    if (diagonal) {
      const int d = family - kDiagonal0;
      offset = {std::uint32_t(d & 1), std::uint32_t((d >> 1) & 1), std::uint32_t((d >> 2) & 1)};
    } else {
      offset[family % 3] = 1;
    }
    const std::uint32_t extra = from == NodeKind::Corner ? 1 : 0;
    for (std::uint32_t k = 0; k < g.nz + extra; ++k) {
      for (std::uint32_t j = 0; j < g.ny + extra; ++j) {
        for (std::uint32_t i = 0; i < g.nx + extra; ++i) {
          const NodeRef a{from, i, j, k};
          const NodeRef b{to, i + offset[0], j + offset[1], k + offset[2]};
          if (!exists(b)) continue;
          const std::size_t sa = g.slot(a), sb = g.slot(b);
          const double stiffness = lattice.bar_stiffness(family, sa);
          if (stiffness == 0) continue;
          const std::array<double, 3> pa = position(a), pb = position(b);
          const NodeState& na = state.nodes(from);
          const NodeState& nb = state.nodes(to);
          std::array<double, 3> x{}, d{};  // undeformed and current bar vectors
          for (int c = 0; c < 3; ++c) {
            x[c] = pb[c] - pa[c];
            d[c] = x[c] + nb.u[c][sb] - na.u[c][sa];
          }
          const double l0 = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
          std::array<double, 3> f{};  // on a, towards b when stretched
          double elongation = 0;
          if (geometry == Geometry::Nonlinear) {
            const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            elongation = l - l0;
            for (int c = 0; c < 3; ++c) f[c] = d[c] / l;
          } else {
            elongation = ((d[0] - x[0]) * x[0] + (d[1] - x[1]) * x[1] + (d[2] - x[2]) * x[2]) / l0;
            for (int c = 0; c < 3; ++c) f[c] = x[c] / l0;
          }
          double k_bar = stiffness;
          if (state.damage.enabled() && elongation > 0) {
            k_bar *= double(state.damage.tension_ratio[family][sa]);
          }
          const double magnitude = k_bar * elongation;
          for (int c = 0; c < 3; ++c) {
            force_at(from, sa)[c] += magnitude * f[c];
            force_at(to, sb)[c] -= magnitude * f[c];
          }
          scale_at(from, sa) += std::abs(magnitude);
          scale_at(to, sb) += std::abs(magnitude);
        }
      }
    }
  }
  for (const MirrorSpring& m : lattice.mirror_springs) {
    const double f = m.stiffness * state.centres.u[m.axis][m.slot];
    out.centre[m.slot][m.axis] -= f;
    out.centre_scale[m.slot] += std::abs(f);
  }
  return out;
}

}  // namespace ldem::testing
