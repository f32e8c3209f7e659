// SPDX-License-Identifier: Apache-2.0
// The kernel's internal_forces against the plain per-bar reference
// (support/reference_forces.hpp) on a lattice that exercises every path:
// random displacements of every node, two materials and removed cells (bar
// stiffnesses that are shares of several cells, and zero), a symmetry face
// (mirror springs), and random damage (tension ratios from broken to intact),
// in both geometries. So the kernel can be rewritten (speed, MPI) safely.
#include "solver/lattice_kernel.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "support/model_builder.hpp"
#include "support/reference_forces.hpp"

namespace ldem {
namespace {

// Strains of up to about 1e-2: the reference's l - L0 loses log10(L0 / |e|)
// digits to cancellation, a relative error of about 2e-16 / 1e-2 of a typical
// bar force, and a node sums 14 bars and a spring. 1e-11 of the node's scale
// (the sum of its force magnitudes) is 100x above that round-off, and far
// below any wrong bar, sign or stiffness (a whole bar's force).
constexpr double kStrain = 1e-2;
constexpr double kTolerance = 1e-11;

Model heterogeneous_box() {
  Model m = testing::box_model(7, 5, 6);
  m.materials.push_back({"stiff", 1.3e9, 0.3, 2100, 0.0});
  m.faces[int(Face::XMin)] = BoundaryKind::Symmetry;
  m.faces[int(Face::ZMin)] = BoundaryKind::Fixed;
  for (std::uint32_t k = 0; k < 6; ++k) {
    for (std::uint32_t j = 0; j < 5; ++j) {
      for (std::uint32_t i = 0; i < 7; ++i) {
        std::uint16_t& cell = m.cell_material[m.cell_index(i, j, k)];
        if (i >= 3 && i <= 4 && k >= 2) cell = 1;             // a barrier
        if (i == 6 && j >= 2 && k >= 4) cell = kRemovedCell;  // a trench corner
      }
    }
  }
  return m;
}

// Random displacements of every real node (ghost slots stay zero), and with
// `damaged` random tension ratios: a quarter broken, a quarter intact, the
// rest in between.
State random_state(const Lattice& lattice, bool damaged, unsigned seed) {
  const LatticeGrid& g = lattice.grid;
  State s;
  s.corners.resize(g.corner_slots());
  s.centres.resize(g.centre_slots());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.5 * kStrain * lattice.cell_size,
                                           0.5 * kStrain * lattice.cell_size);
  for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
    const std::uint32_t extra = kind == NodeKind::Corner ? 1 : 0;
    for (std::uint32_t k = 0; k < g.nz + extra; ++k) {
      for (std::uint32_t j = 0; j < g.ny + extra; ++j) {
        for (std::uint32_t i = 0; i < g.nx + extra; ++i) {
          const std::size_t slot = g.slot({kind, i, j, k});
          for (int a = 0; a < 3; ++a) s.nodes(kind).u[a][slot] = u(rng);
        }
      }
    }
  }
  if (damaged) {
    std::uniform_real_distribution<double> w(-0.5, 1.5);
    for (int f = 0; f < kBarFamilyCount; ++f) {
      const std::size_t slots = f <= kEdgeZ ? g.corner_slots() : g.centre_slots();
      s.damage.max_strain[f].assign(slots, float(kStrain));
      s.damage.tension_ratio[f].resize(slots);
      for (float& ratio : s.damage.tension_ratio[f]) ratio = float(std::clamp(w(rng), 0.0, 1.0));
    }
  }
  return s;
}

// The largest |kernel - reference| of a force component, as a multiple of
// its node's scale; also the largest force, to show the comparison bites.
struct Agreement {
  double worst_relative = 0, largest_force = 0;
};

Agreement compare(const Lattice& lattice, const State& state, Geometry geometry) {
  ForceField corners, centres;
  internal_forces(lattice, state, geometry, corners, centres);
  const testing::ReferenceForces ref = testing::reference_internal_forces(lattice, state, geometry);
  Agreement a;
  for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
    const ForceField& kernel = kind == NodeKind::Corner ? corners : centres;
    const auto& expected = kind == NodeKind::Corner ? ref.corner : ref.centre;
    const auto& scale = kind == NodeKind::Corner ? ref.corner_scale : ref.centre_scale;
    for (std::size_t s = 0; s < expected.size(); ++s) {
      for (int c = 0; c < 3; ++c) {
        const double difference = std::abs(kernel[c][s] - expected[s][c]);
        a.largest_force = std::max(a.largest_force, std::abs(expected[s][c]));
        if (scale[s] == 0) {
          EXPECT_EQ(kernel[c][s], 0.0) << "slot " << s << " axis " << c;  // ghosts, bare nodes
        } else {
          a.worst_relative = std::max(a.worst_relative, difference / scale[s]);
        }
      }
    }
  }
  return a;
}

TEST(InternalForces, MatchTheBarByBarReference) {
  const Model m = heterogeneous_box();
  const Lattice lattice = assemble(m);
  ASSERT_FALSE(lattice.mirror_springs.empty());
  for (const Geometry geometry : {Geometry::Nonlinear, Geometry::Linearised}) {
    for (const bool damaged : {false, true}) {
      const State state = random_state(lattice, damaged, 20261217 + damaged);
      const Agreement a = compare(lattice, state, geometry);
      std::printf("%s, %s: worst |kernel - reference| / scale %.2e, largest force %.3e N\n",
                  geometry == Geometry::Nonlinear ? "nonlinear" : "linearised",
                  damaged ? "damaged" : "intact", a.worst_relative, a.largest_force);
      EXPECT_LT(a.worst_relative, kTolerance);
      // The random strains load the bars: a bar of the ground, 0.33e9 Pa
      // times about 0.1 m^2, at strains of 1e-3 and more.
      EXPECT_GT(a.largest_force, 1e4);
    }
  }
}

// Strains of 1e-9 (a far-field wave): the kernel's stretch (l^2 - L0^2 =
// du.(X + d), divided by (l + L0) l) keeps the digits that l - L0 loses. The
// reference is the same bars in long double (64-bit mantissa), each force
// k (2 X.du + du.du) / ((l + L0) l) d: exact to ~1e-19 of it. The kernel
// agrees to 1e-14 of a node's scale (double round-off: ~2e-16 a bar, at most
// 14 bars adding up, 3e-15),
// where the plain double k (l - L0) / l d is off by ~1e-16 / 1e-9 = 1e-7.
TEST(InternalForces, TinyStrainsKeepTheirDigits) {
  Model m = testing::box_model(4, 3, 3);  // free faces: no mirror springs
  const Lattice lattice = assemble(m);
  const LatticeGrid& g = lattice.grid;
  State state;
  state.corners.resize(g.corner_slots());
  state.centres.resize(g.centre_slots());
  std::mt19937_64 rng(1217);
  std::uniform_real_distribution<double> u(-1e-9 * lattice.cell_size, 1e-9 * lattice.cell_size);
  for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
    const std::uint32_t extra = kind == NodeKind::Corner ? 1 : 0;
    for (std::uint32_t k = 0; k < g.nz + extra; ++k)
      for (std::uint32_t j = 0; j < g.ny + extra; ++j)
        for (std::uint32_t i = 0; i < g.nx + extra; ++i)
          for (int a = 0; a < 3; ++a) state.nodes(kind).u[a][g.slot({kind, i, j, k})] = u(rng);
  }
  ForceField corners, centres;
  internal_forces(lattice, state, Geometry::Nonlinear, corners, centres);
  // The reference, and the plain double formula for contrast.
  std::array<std::vector<std::array<long double, 3>>, 2> exact;
  std::array<std::vector<std::array<double, 3>>, 2> plain;
  std::array<std::vector<double>, 2> scale;
  for (int kind = 0; kind < 2; ++kind) {
    const std::size_t slots = kind == 0 ? g.corner_slots() : g.centre_slots();
    exact[kind].assign(slots, {0, 0, 0});
    plain[kind].assign(slots, {0, 0, 0});
    scale[kind].assign(slots, 0);
  }
  const long double h = 0.5L * lattice.cell_size;
  for (int family = 0; family < kBarFamilyCount; ++family) {
    const bool edge = family <= kEdgeZ, diagonal = family >= kDiagonal0;
    const NodeKind from = edge ? NodeKind::Corner : NodeKind::Centre;
    const NodeKind to = edge || diagonal ? NodeKind::Corner : NodeKind::Centre;
    std::array<int, 3> o{0, 0, 0};  // end node offset
    std::array<long double, 3> x{0, 0, 0};
    if (diagonal) {
      const int d = family - kDiagonal0;
      o = {d & 1, (d >> 1) & 1, (d >> 2) & 1};
      for (int c = 0; c < 3; ++c) x[c] = (2 * o[c] - 1) * h;
    } else {
      o[family % 3] = 1;
      x[family % 3] = 2 * h;
    }
    const long double l0 = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    const std::uint32_t extra = from == NodeKind::Corner ? 1 : 0,
                        end_extra = to == NodeKind::Corner;
    for (std::uint32_t k = 0; k < g.nz + extra; ++k)
      for (std::uint32_t j = 0; j < g.ny + extra; ++j)
        for (std::uint32_t i = 0; i < g.nx + extra; ++i) {
          const NodeRef b{to, i + o[0], j + o[1], k + o[2]};
          if (b.i >= g.nx + end_extra || b.j >= g.ny + end_extra || b.k >= g.nz + end_extra)
            continue;
          const std::size_t sa = g.slot({from, i, j, k}), sb = g.slot(b);
          const long double kb = lattice.bar_stiffness(family, sa);
          if (kb == 0) continue;
          std::array<long double, 3> du{}, d{};
          std::array<double, 3> dd{};
          for (int c = 0; c < 3; ++c) {
            du[c] = (long double)state.nodes(to).u[c][sb] - state.nodes(from).u[c][sa];
            d[c] = x[c] + du[c];
            dd[c] = double(x[c]) + (state.nodes(to).u[c][sb] - state.nodes(from).u[c][sa]);
          }
          const long double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          const long double stretch = 2 * (x[0] * du[0] + x[1] * du[1] + x[2] * du[2]) +
                                      du[0] * du[0] + du[1] * du[1] + du[2] * du[2];
          const long double s = kb * stretch / ((l + l0) * l);
          const double pl = std::sqrt(dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]);
          const double ps = double(kb) * (pl - double(l0)) / pl;
          for (int c = 0; c < 3; ++c) {
            exact[int(from)][sa][c] += s * d[c];
            exact[int(to)][sb][c] -= s * d[c];
            plain[int(from)][sa][c] += ps * dd[c];
            plain[int(to)][sb][c] -= ps * dd[c];
          }
          scale[int(from)][sa] += double(std::abs(s) * l);
          scale[int(to)][sb] += double(std::abs(s) * l);
        }
  }
  double worst_kernel = 0, worst_plain = 0;
  for (int kind = 0; kind < 2; ++kind) {
    const ForceField& kernel = kind == 0 ? corners : centres;
    for (std::size_t s = 0; s < scale[kind].size(); ++s) {
      if (scale[kind][s] == 0) continue;
      for (int c = 0; c < 3; ++c) {
        const long double e = exact[kind][s][c];
        worst_kernel = std::max(worst_kernel, double(std::abs(kernel[c][s] - e)) / scale[kind][s]);
        worst_plain =
            std::max(worst_plain, double(std::abs(plain[kind][s][c] - e)) / scale[kind][s]);
      }
    }
  }
  std::printf("strain 1e-9: kernel %.2e, plain k (l - L0) %.2e of a node's scale\n", worst_kernel,
              worst_plain);
  EXPECT_LT(worst_kernel, 1e-14);
  EXPECT_GT(worst_plain, 1e-10);  // the comparison tells a formula that loses digits
}

TEST(InternalForces, TheReferenceSeesAWrongStiffness) {
  // The comparison is sharp enough to catch one bar off by 1 %.
  const Model m = heterogeneous_box();
  const Lattice lattice = assemble(m);
  Lattice changed = lattice;
  const std::size_t slot = lattice.grid.centre_slot(2, 2, 3);
  ASSERT_GT(changed.stiffness[kDiagonal0 + 5][slot], 0.0f);
  changed.stiffness[kDiagonal0 + 5][slot] *= 1.01f;
  const State state = random_state(lattice, false, 7);
  ForceField corners, centres;
  internal_forces(changed, state, Geometry::Nonlinear, corners, centres);
  const testing::ReferenceForces ref =
      testing::reference_internal_forces(lattice, state, Geometry::Nonlinear);
  double worst = 0;
  for (int c = 0; c < 3; ++c) {
    worst =
        std::max(worst, std::abs(centres[c][slot] - ref.centre[slot][c]) / ref.centre_scale[slot]);
  }
  EXPECT_GT(worst, 1e3 * kTolerance);
}

}  // namespace
}  // namespace ldem
