// SPDX-License-Identifier: Apache-2.0
// A symmetry face (SPEC 2.4) is a mirror: a half box with one reproduces the
// matching half of the full box, step by step, in both geometries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "solver/lattice_kernel.hpp"
#include "solver/simulation.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

constexpr std::uint32_t kHalfCells = 6, kNy = 4, kNz = 6;
constexpr double kCell = 0.5, kTop = kNz * kCell, kY0 = 1.0;  // the driven node: (0, kY0, kTop)

// Full box x in [-3, 3] m, or its half x in [0, 3] m with x_min a symmetry
// face; free faces but a fixed bottom. The corner node at (0, kY0, kTop), on
// the mirror plane, is driven along z by a prescribed displacement, which
// both models apply identically (a prescribed motion needs no halving).
Model box(bool half, Geometry geometry) {
  Model m = testing::box_model(half ? kHalfCells : 2 * kHalfCells, kNy, kNz, kCell);
  m.domain.origin = {half ? 0.0 : -double(kHalfCells) * kCell, 0, 0};
  m.geometry = geometry;
  m.faces[int(Face::ZMin)] = BoundaryKind::Fixed;
  if (half) m.faces[int(Face::XMin)] = BoundaryKind::Symmetry;
  m.excitations.push_back({"drive", 1e-3, TimeFunction(SineBurst{60, 0, 1.0 / 30}),
                           PrescribedDisplacementTarget{{0, kY0, kTop}, Axis::Z, std::nullopt}});
  return m;
}

struct Comparison {
  double max_difference = 0;    // m: |u_half - u_full| over all half-box nodes and axes
  double max_mirror_error = 0;  // m: |u_x(full, -x) + u_x(half, x)| and the same for y, z
  double max_displacement = 0;  // m
};

Comparison compare_after(Geometry geometry, int steps) {
  const Model half = box(true, geometry), full = box(false, geometry);
  Prepared half_prepared = testing::prepared(half), full_prepared = testing::prepared(full);
  half_prepared.time_step.dt = full_prepared.time_step.dt =
      0.9 * std::min(half_prepared.time_step.limit, full_prepared.time_step.limit);
  // One thread: these boxes are a few hundred nodes, and the kernel's bits do
  // not depend on the thread count anyway.
  auto h = Simulation::create(half, std::move(half_prepared), {1});
  auto f = Simulation::create(full, std::move(full_prepared), {1});
  EXPECT_TRUE(h.ok() && f.ok());
  for (int n = 0; n < steps; ++n) {
    for (Simulation* s : {h.value().get(), f.value().get()}) {
      s->compute_step();
      s->commit_step();
    }
  }
  const State& hs = h.value()->state();
  const State& fs = f.value()->state();
  const LatticeGrid& hg = h.value()->lattice().grid;
  const LatticeGrid& fg = f.value()->lattice().grid;
  Comparison c;
  for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
    const std::uint32_t extra = kind == NodeKind::Corner ? 1 : 0;
    for (std::uint32_t k = 0; k < kNz + extra; ++k) {
      for (std::uint32_t j = 0; j < kNy + extra; ++j) {
        for (std::uint32_t i = 0; i < kHalfCells + extra; ++i) {
          const std::size_t sh = hg.slot({kind, i, j, k});
          // The partner at +x, and the mirror image at -x: corner x = i L maps
          // to full index 6 + i and 6 - i, centre x = (i + 1/2) L to 6 + i and 5 - i.
          const std::size_t sp = fg.slot({kind, i + kHalfCells, j, k});
          const std::size_t sm = fg.slot({kind, kHalfCells - 1 + extra - i, j, k});
          for (int a = 0; a < 3; ++a) {
            const double uh = hs.nodes(kind).u[a][sh];
            const double sign = a == 0 ? -1.0 : 1.0;
            c.max_displacement = std::max(c.max_displacement, std::abs(uh));
            c.max_difference = std::max(c.max_difference, std::abs(uh - fs.nodes(kind).u[a][sp]));
            c.max_mirror_error =
                std::max(c.max_mirror_error, std::abs(uh - sign * fs.nodes(kind).u[a][sm]));
          }
        }
      }
    }
  }
  return c;
}

// Round-off, not more: the plane nodes of the half box have half masses and
// half-stiffness in-plane bars, and their bar forces are summed in another
// order than in the full box, so the bits differ; over 200 steps of a stable
// linear(ised) recurrence such differences stay near 1e-16 of the motion,
// grown by at most a few decades. 1e-10 is far below any modelling error.
constexpr double kRoundOff = 1e-10;

void expect_mirror(Geometry geometry, const char* name) {
  const Comparison c = compare_after(geometry, 200);
  std::printf("%s: max |u| %.3e m; max |u_half - u_full| %.3e m (%.2e relative); mirror %.3e m\n",
              name, c.max_displacement, c.max_difference, c.max_difference / c.max_displacement,
              c.max_mirror_error);
  EXPECT_GT(c.max_displacement, 1e-5);
  EXPECT_LE(c.max_difference, kRoundOff * c.max_displacement);
  EXPECT_LE(c.max_mirror_error, kRoundOff * c.max_displacement);
}

// The force behind the step: for a mirror-symmetric displacement, every free
// DOF of the half box feels the same force per unit mass as its partner in
// the full box (the plane's corner nodes have half the mass and half the bars).
// For the centre nodes next to the plane this needs the centre bar that
// crosses it in the full box (stiffness k_c, elongation 2 u_n): in the half
// box it acts as a spring of stiffness 2 k_c to ground on the normal DOF, in
// either geometry (the bar stays along the normal under mirrored motion).
// At nu != 1/4 the dilatation term (docs/poisson.md) must mirror too: a plane
// node has 4 diagonals where the full box has 8 of mirror-equal strain.
void expect_mirrored_forces(Geometry geometry, double nu = 0.25) {
  Model half = testing::box_model(kHalfCells, kNy, kNz, kCell, 0.33e9, nu);
  Model full = testing::box_model(2 * kHalfCells, kNy, kNz, kCell, 0.33e9, nu);
  half.faces[int(Face::XMin)] = BoundaryKind::Symmetry;
  full.domain.origin = {-double(kHalfCells) * kCell, 0, 0};
  const Lattice hl = assemble(half), fl = assemble(full);
  State hs, fs;
  hs.corners.resize(hl.grid.corner_slots());
  hs.centres.resize(hl.grid.centre_slots());
  fs.corners.resize(fl.grid.corner_slots());
  fs.centres.resize(fl.grid.centre_slots());
  std::uint64_t r = 7;
  auto random = [&r] {
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    return 1e-4 * (double(r >> 11) * 0x1.0p-53 - 0.5);  // m
  };
  for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
    const std::uint32_t extra = kind == NodeKind::Corner ? 1 : 0;
    for (std::uint32_t k = 0; k < kNz + extra; ++k) {
      for (std::uint32_t j = 0; j < kNy + extra; ++j) {
        for (std::uint32_t i = 0; i < kHalfCells + extra; ++i) {
          for (int a = 0; a < 3; ++a) {
            const double u = kind == NodeKind::Corner && i == 0 && a == 0 ? 0.0 : random();
            hs.nodes(kind).u[a][hl.grid.slot({kind, i, j, k})] = u;
            fs.nodes(kind).u[a][fl.grid.slot({kind, i + kHalfCells, j, k})] = u;
            fs.nodes(kind).u[a][fl.grid.slot({kind, kHalfCells - 1 + extra - i, j, k})] =
                a == 0 ? -u : u;
          }
        }
      }
    }
  }
  ForceField hc, hz, fc, fz;
  internal_forces(hl, hs, geometry, hc, hz);
  internal_forces(fl, fs, geometry, fc, fz);
  double worst = 0, largest = 0;
  std::string where;
  for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
    const std::uint32_t extra = kind == NodeKind::Corner ? 1 : 0;
    const ForceField& hf = kind == NodeKind::Corner ? hc : hz;
    const ForceField& ff = kind == NodeKind::Corner ? fc : fz;
    for (std::uint32_t k = 0; k < kNz + extra; ++k) {
      for (std::uint32_t j = 0; j < kNy + extra; ++j) {
        for (std::uint32_t i = 0; i < kHalfCells + extra; ++i) {
          const std::size_t sh = hl.grid.slot({kind, i, j, k});
          const std::size_t sf = fl.grid.slot({kind, i + kHalfCells, j, k});
          for (int a = 0; a < 3; ++a) {
            if (hl.nodes(kind).fixed[a][sh]) continue;
            const double ah = hf[a][sh] / hl.nodes(kind).mass[sh];
            const double af = ff[a][sf] / fl.nodes(kind).mass[sf];
            largest = std::max(largest, std::abs(af));
            if (std::abs(ah - af) > worst) {
              worst = std::abs(ah - af);
              where = std::string(kind == NodeKind::Corner ? "corner" : "centre") + " (" +
                      std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) +
                      ") axis " + std::to_string(a);
            }
          }
        }
      }
    }
  }
  std::printf("nu %.2f: max |F/m (half) - F/m (full)| = %.2e of max |F/m|, at %s\n", nu,
              worst / largest, where.c_str());
  // One force is a sum of at most 14 bar terms, each exact to 1e-16.
  EXPECT_LE(worst, 1e-13 * largest) << "worst at " << where;
}

TEST(SymmetryFace, MirroredDisplacementGivesTheFullBoxForcesPerUnitMassWithNonlinearGeometry) {
  expect_mirrored_forces(Geometry::Nonlinear);
  expect_mirrored_forces(Geometry::Nonlinear, 0.45);
}

TEST(SymmetryFace, MirroredDisplacementGivesTheFullBoxForcesPerUnitMassWithLinearisedGeometry) {
  expect_mirrored_forces(Geometry::Linearised);
  expect_mirrored_forces(Geometry::Linearised, 0.45);
}

TEST(SymmetryFace, HalfBoxEqualsTheMatchingHalfOfTheFullBoxWithNonlinearGeometry) {
  expect_mirror(Geometry::Nonlinear, "nonlinear");
}

TEST(SymmetryFace, HalfBoxEqualsTheMatchingHalfOfTheFullBoxWithLinearisedGeometry) {
  expect_mirror(Geometry::Linearised, "linearised");
}

}  // namespace
}  // namespace ldem
