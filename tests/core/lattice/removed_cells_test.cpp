// SPDX-License-Identifier: Apache-2.0
// Removed cells (open trenches, flaws): their shares vanish, so the walls of
// the hole are free surfaces.
#include <gtest/gtest.h>

#include "lattice/lattice.hpp"
#include "solver/simulation.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

Model with_removed_cells(Model m, std::uint32_t from_i) {
  for (std::uint32_t k = 0; k < m.domain.nz; ++k) {
    for (std::uint32_t j = 0; j < m.domain.ny; ++j) {
      for (std::uint32_t i = from_i; i < m.domain.nx; ++i) {
        m.cell_material[m.cell_index(i, j, k)] = kRemovedCell;
      }
    }
  }
  return m;
}

TEST(RemovedCells, MassIsThatOfTheRemainingVolume) {
  const Model m = with_removed_cells(testing::box_model(8, 3, 4, 0.5, 1e9, 0.25, 2000), 5);
  EXPECT_NEAR(assemble(m).total_mass() / (2000 * 5 * 3 * 4 * 0.125), 1.0, 1e-12);
}

TEST(RemovedCells, ABoxWithItsEndRemovedMovesExactlyLikeTheShorterBox) {
  // The cut face of the long box is a free face: same masses, same bar
  // shares, and the missing bars add exact zeros, so the bits agree.
  Model shorter = testing::box_model(5, 4, 5);
  shorter.faces[int(Face::ZMin)] = BoundaryKind::Fixed;
  shorter.excitations.push_back(
      {"push", 2e4, TimeFunction(Ricker{60, 0.02}), PointForceTarget{{1.0, 1.0, 2.5}, Axis::X}});
  shorter.fixed_dt = 2e-4;
  shorter.end_time = 0.05;
  Model longer = shorter;
  longer.domain.nx = 8;
  longer.cell_material.assign(8 * 4 * 5, 0);
  longer = with_removed_cells(longer, 5);

  auto a = Simulation::create(shorter, testing::prepared(shorter), {});
  auto b = Simulation::create(longer, testing::prepared(longer), {});
  ASSERT_TRUE(a.ok() && b.ok());
  for (std::uint64_t n = 0; n < a.value()->time_step().steps; ++n) {
    for (auto* s : {a.value().get(), b.value().get()}) {
      s->compute_step();
      s->commit_step();
    }
  }
  const LatticeGrid& ga = a.value()->lattice().grid;
  const LatticeGrid& gb = b.value()->lattice().grid;
  double largest = 0;
  for (std::uint32_t k = 0; k <= 5; ++k) {
    for (std::uint32_t j = 0; j <= 4; ++j) {
      for (std::uint32_t i = 0; i <= 5; ++i) {
        for (int axis = 0; axis < 3; ++axis) {
          const double ua = a.value()->state().corners.u[axis][ga.corner_slot(i, j, k)];
          const double ub = b.value()->state().corners.u[axis][gb.corner_slot(i, j, k)];
          ASSERT_EQ(ua, ub) << "corner " << i << "," << j << "," << k << " axis " << axis;
          largest = std::max(largest, std::abs(ua));
        }
      }
    }
  }
  EXPECT_GT(largest, 1e-7);  // the comparison is not of two resting bodies
  // The removed cells' centre nodes have no mass and never move.
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_EQ(b.value()->state().centres.u[axis][gb.centre_slot(6, 1, 2)], 0.0);
  }
}

}  // namespace
}  // namespace ldem
