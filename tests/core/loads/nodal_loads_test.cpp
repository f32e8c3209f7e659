// SPDX-License-Identifier: Apache-2.0
// Excitations as per-DOF loads: a pressure patch's total force is pressure x
// its area on the face, split by tributary area and pushing into the body;
// point forces and prescribed motion land on their nearest node; two loads on
// one DOF are one entry, and a force on a prescribed DOF knows it.
#include "loads/nodal_loads.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/model_builder.hpp"

namespace ldem {
namespace {

double total_weight(const NodalLoads& loads, int axis) {
  double total = 0;
  for (const ForcedDof& f : loads.forced) {
    if (f.dof.axis != axis) continue;
    for (const ForcedDof::Term& t : f.terms) total += t.weight;
  }
  return total;
}

TEST(NodalLoads, PressureOnAPatchSumsToPressureTimesItsAreaIntoTheBody) {
  Model m = testing::box_model(6, 4, 3);  // 3 x 2 x 1.5 m
  // 1.3 m x 0.7 m, cutting cells partly: the exact overlap counts.
  m.excitations.push_back({"p", 2e4, TimeFunction(Constant{0}),
                           PressureTarget{Face::ZMax, {{0.4, 0.55, 0}, {1.7, 1.25, 0}}}});
  const Lattice lattice = assemble(m);
  const NodalLoads loads = build_nodal_loads(m, lattice);
  EXPECT_TRUE(loads.prescribed.empty());
  EXPECT_NEAR(total_weight(loads, 2), -2e4 * 1.3 * 0.7, 1e-9 * 2e4);  // -z on the top face
  EXPECT_EQ(total_weight(loads, 0), 0);
  for (const ForcedDof& f : loads.forced) {
    EXPECT_EQ(f.dof.kind, NodeKind::Corner);
    EXPECT_EQ(f.prescribed, -1);
    // One term from each face cell the corner belongs to (up to four).
    EXPECT_GE(f.terms.size(), 1u);
    EXPECT_LE(f.terms.size(), 4u);
    for (const ForcedDof::Term& term : f.terms) {
      EXPECT_EQ(term.excitation, 0u);
      EXPECT_LT(term.weight, 0);
    }
  }
  // On the bottom face the same pressure pushes +z.
  m.excitations[0].target = PressureTarget{Face::ZMin, {{0, 0, 0}, {3, 2, 0}}};
  EXPECT_NEAR(total_weight(build_nodal_loads(m, lattice), 2), 2e4 * 3 * 2, 1e-9 * 2e4);
}

TEST(NodalLoads, PressureActsOnlyWhereMaterialIsUnderTheFace) {
  Model m = testing::box_model(4, 4, 2);  // 2 x 2 x 1 m
  for (std::uint32_t j = 0; j < 4; ++j) {
    for (std::uint32_t i = 0; i < 2; ++i) m.cell_material[m.cell_index(i, j, 1)] = kRemovedCell;
  }
  m.excitations.push_back(
      {"p", 1e3, TimeFunction(Constant{0}), PressureTarget{Face::ZMax, {{0, 0, 0}, {2, 2, 0}}}});
  const NodalLoads loads = build_nodal_loads(m, assemble(m));
  EXPECT_NEAR(total_weight(loads, 2), -1e3 * 1.0 * 2.0, 1e-9);  // half the face remains
}

TEST(NodalLoads, PointLoadsGoToTheNearestNodeAndShareADof) {
  Model m = testing::box_model(4, 4, 4);
  const Vec3 near_centre{0.76, 0.74, 0.77};  // nearest: centre (1, 1, 1) at 0.75
  m.excitations.push_back(
      {"f1", 10, TimeFunction(Constant{0}), PointForceTarget{near_centre, Axis::Y}});
  m.excitations.push_back(
      {"f2", 5, TimeFunction(Constant{0}), PointForceTarget{near_centre, Axis::Y}});
  m.excitations.push_back({"u", 1e-3, TimeFunction(Constant{0}),
                           PrescribedDisplacementTarget{near_centre, Axis::Y, 0.5}});
  m.excitations[2].active_from = 0.25;
  m.excitations.push_back({"v", 1e-3, TimeFunction(Constant{0}),
                           PrescribedDisplacementTarget{{2.0, 2.0, 2.0}, Axis::Z, std::nullopt}});
  const Lattice lattice = assemble(m);
  const NodalLoads loads = build_nodal_loads(m, lattice);
  const std::uint32_t centre = std::uint32_t(lattice.grid.centre_slot(1, 1, 1));
  ASSERT_EQ(loads.forced.size(), 1u);
  const ForcedDof& f = loads.forced[0];
  EXPECT_EQ(f.dof.kind, NodeKind::Centre);
  EXPECT_EQ(f.dof.slot, centre);
  EXPECT_EQ(f.dof.axis, 1);
  ASSERT_EQ(f.terms.size(), 2u);
  EXPECT_EQ(f.terms[0].excitation + f.terms[1].excitation, 1u);
  EXPECT_EQ(f.terms[0].weight + f.terms[1].weight, 15);
  ASSERT_EQ(loads.prescribed.size(), 2u);
  EXPECT_EQ(f.prescribed, 0);  // the force yields to the motion of its DOF
  const PrescribedDof& u = loads.prescribed[0];
  EXPECT_EQ(u.dof.slot, centre);
  EXPECT_EQ(u.excitation, 2u);
  EXPECT_EQ(u.release_time, 0.5);
  EXPECT_EQ(u.start_time, 0.25);
  const PrescribedDof& v = loads.prescribed[1];  // (2, 2, 2) is corner (4, 4, 4)
  EXPECT_EQ(v.dof.kind, NodeKind::Corner);
  EXPECT_EQ(v.dof.slot, std::uint32_t(lattice.grid.corner_slot(4, 4, 4)));
  EXPECT_EQ(v.release_time, std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace ldem
