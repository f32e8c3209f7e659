// SPDX-License-Identifier: Apache-2.0
// Lattice topology, mass and the homogenised elastic tensor (SPEC 2.1).
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "lattice/lattice.hpp"
#include "solver/lattice_kernel.hpp"
#include "support/lattice_nodes.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

std::uint64_t count_bars(const Lattice& lat) {
  std::uint64_t n = 0;
  for (const auto& family : lat.stiffness) {
    for (float k : family) n += k != 0.0f;
  }
  return n;
}

TEST(Assemble, Simulation1BoxHasThePapersNodeAndBarCounts) {
  const Model m = testing::box_model(240, 5, 48);
  const Lattice lat = assemble(m);
  EXPECT_EQ(lat.grid.node_count(), 128454u);
  EXPECT_EQ(lat.grid.cell_count(), 57600u);
  EXPECT_EQ(lat.grid.bar_count(), 819653u);
  // Every bar the formulas count has a stiffness, and no other slot does.
  EXPECT_EQ(count_bars(lat), lat.grid.bar_count());
}

TEST(Assemble, TotalMassIsDensityTimesVolume) {
  const Model m = testing::box_model(7, 3, 5, 0.5, 1e9, 0.25, 1750);
  const Lattice lat = assemble(m);
  const double volume = 7 * 3 * 5 * 0.125;
  EXPECT_NEAR(lat.total_mass() / (1750 * volume), 1.0, 1e-12);
}

TEST(Assemble, FreeFaceEdgesGetHalfAndDomainEdgesAQuarterStiffness) {
  const Model m = testing::box_model(3, 3, 3);
  const Lattice lat = assemble(m);
  const auto& g = lat.grid;
  EXPECT_EQ(lat.stiffness[kEdgeX][g.corner_slot(1, 1, 1)], 1.0f);   // interior
  EXPECT_EQ(lat.stiffness[kEdgeX][g.corner_slot(1, 0, 1)], 0.5f);   // on a face
  EXPECT_EQ(lat.stiffness[kEdgeX][g.corner_slot(1, 0, 0)], 0.25f);  // on a domain edge
  EXPECT_EQ(lat.stiffness[kCentreX][g.centre_slot(0, 0, 0)], 1.0f);
  EXPECT_EQ(lat.stiffness[kCentreX][g.centre_slot(2, 0, 0)], 0.0f);  // no cell beyond
  // Eq. 1-4 for nu = 0.25: A_n = 0.4 L^2 and E A_d / L_d = 1.5 * 0.4 E L.
  const BarStiffnessFactors f = bar_stiffness_factors(0.25);
  EXPECT_DOUBLE_EQ(f.delta, 1.125);
  EXPECT_DOUBLE_EQ(f.phi, 0.4);
  EXPECT_NEAR(lat.reference_stiffness[kDiagonal0] / lat.reference_stiffness[kEdgeX], 1.5, 1e-15);
}

// Applies the affine displacement u = eps X to every node and returns the
// stored elastic energy per unit volume of the linearised lattice.
double energy_density(const Lattice& lat, const Eigen::Matrix3d& eps) {
  State s;
  s.corners.resize(lat.grid.corner_slots());
  s.centres.resize(lat.grid.centre_slots());
  const auto& g = lat.grid;
  testing::for_each_node(lat, [&](const NodeRef& n, std::size_t slot, const Vec3& p) {
    const Eigen::Vector3d u = eps * Eigen::Vector3d(p.x, p.y, p.z);
    for (int a = 0; a < 3; ++a) s.nodes(n.kind).u[a][slot] = u[a];
  });
  const double volume = g.cell_count() * std::pow(lat.cell_size, 3);
  return elastic_energy(lat, s, Geometry::Linearised, false) / volume;
}

// Voigt order xx, yy, zz, yz, xz, xy with engineering shear strains.
Eigen::Matrix3d voigt_strain(int i) {
  static const int rows[6] = {0, 1, 2, 1, 0, 0}, cols[6] = {0, 1, 2, 2, 2, 1};
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  const double v = i < 3 ? 1.0 : 0.5;
  e(rows[i], cols[i]) = v;
  e(cols[i], rows[i]) = v;
  return e;
}

// The bulk energy density of a block under affine strain: a block's energy is
// multilinear in (nx, ny, nz) (faces and edges add lower-order terms), so the
// mixed third difference over eight blocks isolates the per-cell term.
double bulk_energy_density(const Eigen::Matrix3d& eps, double young) {
  double w = 0;
  for (int c = 0; c < 8; ++c) {
    const int a = c & 1, b = (c >> 1) & 1, d = (c >> 2) & 1;
    const Lattice lat = assemble(testing::box_model(3 + a, 3 + b, 3 + d, 0.5, young));
    const double volume = double(lat.grid.cell_count()) * std::pow(lat.cell_size, 3);
    const double sign = ((a + b + d) % 2 == 1) ? 1.0 : -1.0;
    w += sign * energy_density(lat, eps) * volume;
  }
  return w / std::pow(0.5, 3);
}

TEST(Assemble, HomogenisedTensorIsIsotropicWithLambdaEqualMuForNuQuarter) {
  const double young = 0.33e9;
  const double strain = 1e-4;
  Eigen::Matrix<double, 6, 6> c;
  for (int i = 0; i < 6; ++i) {
    c(i, i) = 2 * bulk_energy_density(strain * voigt_strain(i), young) / (strain * strain);
  }
  for (int i = 0; i < 6; ++i) {
    for (int j = i + 1; j < 6; ++j) {
      const double both = 2 *
                          bulk_energy_density(strain * (voigt_strain(i) + voigt_strain(j)), young) /
                          (strain * strain);
      c(i, j) = c(j, i) = 0.5 * (both - c(i, i) - c(j, j));
    }
  }
  const double lambda = 0.4 * young, mu = 0.4 * young;
  Eigen::Matrix<double, 6, 6> iso = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) iso(i, j) = lambda + (i == j ? 2 * mu : 0);
    iso(i + 3, i + 3) = mu;
  }
  EXPECT_LT((c - iso).cwiseAbs().maxCoeff() / young, 1e-12) << "C / E =\n" << c / young;
}

}  // namespace
}  // namespace ldem
