// SPDX-License-Identifier: Apache-2.0
// The internal forces of a lattice computed the plain way, bar by bar (what
// LAMMPS' single() is to its compute()): for every bar, its two end nodes
// from the lattice coordinates, its length, the force k (l - L0) along it (k
// the secant stiffness in tension when damaged), added to both ends; then the
// mirror springs. With the dilatation term (docs/poisson.md), first each
// node's theta = (3 / its diagonal count) sum of its diagonals' Green
// strains, then each diagonal's extra axial force (w_a p_a + w_b p_b) d / L_d^2,
// p = K_v V theta (times the smallest tension ratio of its diagonals in tension).
// No rows, no ghosts, no shared helpers with the kernel: only
// the lattice's data (stiffness, tension ratios, springs) and the grid's slot
// numbering, so that the kernel can be checked against it (lattice_kernel_test).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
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
  // Visits every diagonal bar present: f(centre slot, corner slot, family,
  // strain, bar vector, current bar vector).
  auto for_each_diagonal = [&](auto&& f) {
    for (int family = kDiagonal0; family < kBarFamilyCount; ++family) {
      const int d = family - kDiagonal0;
      for (std::uint32_t k = 0; k < g.nz; ++k) {
        for (std::uint32_t j = 0; j < g.ny; ++j) {
          for (std::uint32_t i = 0; i < g.nx; ++i) {
            const NodeRef a{NodeKind::Centre, i, j, k};
            const NodeRef b{NodeKind::Corner, i + (d & 1), j + ((d >> 1) & 1), k + ((d >> 2) & 1)};
            const std::size_t sa = g.slot(a), sb = g.slot(b);
            if (lattice.bar_stiffness(family, sa) == 0) continue;
            const std::array<double, 3> pa = position(a), pb = position(b);
            std::array<double, 3> x{}, dx{};
            for (int c = 0; c < 3; ++c) {
              x[c] = pb[c] - pa[c];
              dx[c] = x[c] + state.corners.u[c][sb] - state.centres.u[c][sa];
            }
            const double l0 = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
            // Green strain (l^2 - L0^2) / (2 L0^2), or its linear part.
            const double strain =
                geometry == Geometry::Nonlinear
                    ? (dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2] - l0 * l0) / (2 * l0 * l0)
                    : ((dx[0] - x[0]) * x[0] + (dx[1] - x[1]) * x[1] + (dx[2] - x[2]) * x[2]) /
                          (l0 * l0);
            f(sa, sb, family, strain, x, dx, l0);
          }
        }
      }
    }
  };
  // Per node kind and slot: diagonal count, strain sum, smallest tension ratio.
  std::array<std::vector<double>, 2> count, strain_sum, ratio, weight, pressure;
  const bool dilatation = lattice.has_dilatation();
  if (dilatation) {
    for (int kind = 0; kind < 2; ++kind) {
      const std::size_t slots = kind == 0 ? g.corner_slots() : g.centre_slots();
      count[kind].assign(slots, 0);
      strain_sum[kind].assign(slots, 0);
      ratio[kind].assign(slots, 1);
      weight[kind].assign(slots, 0);
      pressure[kind].assign(slots, 0);
    }
    for_each_diagonal(
        [&](std::size_t sa, std::size_t sb, int family, double strain, auto&&, auto&&, double) {
          const double r =
              state.damage.enabled() ? double(state.damage.tension_ratio[family][sa]) : 1.0;
          for (const auto& [kind, slot] : {std::pair<int, std::size_t>{1, sa}, {0, sb}}) {
            count[kind][slot] += 1;
            strain_sum[kind][slot] += strain;
            ratio[kind][slot] = std::min(ratio[kind][slot], r);
          }
        });
    for (int kind = 0; kind < 2; ++kind) {
      const NodeTable& t = kind == 0 ? lattice.corners : lattice.centres;
      for (std::size_t s = 0; s < count[kind].size(); ++s) {
        if (count[kind][s] == 0) continue;
        weight[kind][s] = 3 / count[kind][s];
        const double theta = weight[kind][s] * strain_sum[kind][s];
        pressure[kind][s] = t.dilatation_modulus[s] * theta * (theta > 0 ? ratio[kind][s] : 1.0);
      }
    }
    for_each_diagonal(
        [&](std::size_t sa, std::size_t sb, int, double, auto&& x, auto&& dx, double l0) {
          // dE/dx_b = d / L0^2 (X / L0^2 linearised).
          const double n =
              (weight[1][sa] * pressure[1][sa] + weight[0][sb] * pressure[0][sb]) / (l0 * l0);
          double magnitude = 0;
          for (int c = 0; c < 3; ++c) {
            const double f = n * (geometry == Geometry::Nonlinear ? dx[c] : x[c]);
            out.centre[sa][c] += f;
            out.corner[sb][c] -= f;
            magnitude += f * f;
          }
          out.centre_scale[sa] += std::sqrt(magnitude);
          out.corner_scale[sb] += std::sqrt(magnitude);
        });
  }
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
