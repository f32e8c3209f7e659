// SPDX-License-Identifier: Apache-2.0
// The dilatation lattice (docs/poisson.md) against elasticity theory, from
// the code's own energy and force routines:
// - the homogenised elastic tensor of the infinite lattice: the energy per
//   cell of an affine strain, isolated exactly as the coefficient of
//   nx ny nz in the energy of finite blocks (their energy under an affine
//   field is trilinear in nx, ny, nz: every bar, node and boundary class
//   comes in counts that are products of linear factors);
// - plane-wave speeds along [100], [110] and [111]: the Bloch dynamical
//   matrix at a node far from the faces, from the forces of cos and sin
//   displacement patterns, against the isotropic long-wave speeds and the
//   lattice's dispersion at 10 points per S wavelength;
// - the stable step of a free block against the research note's values.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "solver/lattice_kernel.hpp"
#include "solver/stable_step.hpp"
#include "support/lattice_nodes.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

constexpr double kE = 0.33e9, kRho = 1750, kCell = 0.5;

struct Lame {
  double lambda, mu;
};
Lame lame(double nu) { return {kE * nu / ((1 + nu) * (1 - 2 * nu)), kE / (2 * (1 + nu))}; }

Model block(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz, double nu, bool dilatation) {
  Model m = testing::box_model(nx, ny, nz, kCell, kE, nu, kRho);
  m.materials[0].dilatation_lattice = dilatation;
  m.geometry = Geometry::Linearised;
  return m;
}

// Every node of the lattice displaced by u(x) = f(x).
template <typename Field>
State displaced(const Lattice& lat, Field&& f) {
  State s;
  s.corners.resize(lat.grid.corner_slots());
  s.centres.resize(lat.grid.centre_slots());
  testing::for_each_node(lat, [&](const NodeRef& n, std::size_t slot, const Vec3& x) {
    const std::array<double, 3> u = f(x, n.kind);
    for (int a = 0; a < 3; ++a) s.nodes(n.kind).u[a][slot] = u[a];
  });
  return s;
}

// J/m^3: the energy density of the infinite lattice under the affine strain
// `eps` (symmetric), as the nx ny nz coefficient of the blocks' energies.
double energy_density(double nu, bool dilatation, const std::array<std::array<double, 3>, 3>& eps) {
  constexpr std::uint32_t n = 3;
  double coefficient = 0;
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      for (int c = 0; c < 2; ++c) {
        const Lattice lat = assemble(block(n + a, n + b, n + c, nu, dilatation));
        const State s = displaced(lat, [&](const Vec3& x, NodeKind) {
          std::array<double, 3> u{};
          for (int r = 0; r < 3; ++r) u[r] = eps[r][0] * x.x + eps[r][1] * x.y + eps[r][2] * x.z;
          return u;
        });
        const double sign = (a + b + c) % 2 == 1 ? 1.0 : -1.0;  // + for the (n+1)^3 corner
        coefficient += sign * elastic_energy(lat, s, Geometry::Linearised, false);
      }
    }
  }
  return coefficient / (kCell * kCell * kCell);
}

struct Cubic {
  double c11, c12, c44;
};

Cubic elastic_constants(double nu, bool dilatation) {
  constexpr double e = 1e-4;
  // W = C11 e^2 / 2; (C11 + C12) e^2 for e_xx = e_yy = e; C44 e^2 / 2 for gamma_xy = e.
  const double w_xx = energy_density(nu, dilatation, {{{e, 0, 0}, {0, 0, 0}, {0, 0, 0}}});
  const double w_xy = energy_density(nu, dilatation, {{{e, 0, 0}, {0, e, 0}, {0, 0, 0}}});
  const double w_shear =
      energy_density(nu, dilatation, {{{0, e / 2, 0}, {e / 2, 0, 0}, {0, 0, 0}}});
  const double c11 = 2 * w_xx / (e * e);
  return {c11, w_xy / (e * e) - c11, 2 * w_shear / (e * e)};
}

TEST(DilatationLattice, ElasticTensorIsIsotropicForEveryPoissonRatio) {
  // The energies are sums of ~1e3 terms of one sign; the triple difference
  // keeps the per-cell part to ~1e-13 of it. 1e-10 separates round-off from
  // any wrong weight, share or stiffness (each changes C by percent).
  for (const double nu : {0.0, 0.1, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45}) {
    const Lame l = lame(nu);
    const Cubic c = elastic_constants(nu, true);
    std::printf(
        "nu %.2f: C11 %.10e (lambda+2mu %.10e), C12 %.10e (lambda %.10e), C44 %.10e "
        "(mu %.10e)\n",
        nu, c.c11, l.lambda + 2 * l.mu, c.c12, l.lambda, c.c44, l.mu);
    EXPECT_NEAR(c.c11 / (l.lambda + 2 * l.mu), 1.0, 1e-10) << nu;
    EXPECT_NEAR(c.c12, l.lambda, 1e-10 * (l.lambda + 2 * l.mu)) << nu;
    EXPECT_NEAR(c.c44 / l.mu, 1.0, 1e-10) << nu;
  }
}

TEST(DilatationLattice, BarsAloneKeepTheCauchyRelation) {
  // The paper's lattice (Eq. 1-4): C11 and C12 right, C44 = C12 = lambda.
  for (const double nu : {0.2, 0.3, 0.4}) {
    const Lame l = lame(nu);
    const Cubic c = elastic_constants(nu, false);
    EXPECT_NEAR(c.c11 / (l.lambda + 2 * l.mu), 1.0, 1e-10) << nu;
    EXPECT_NEAR(c.c12 / l.lambda, 1.0, 1e-10) << nu;
    EXPECT_NEAR(c.c44 / l.lambda, 1.0, 1e-10) << nu;
  }
}

// Phase speeds (m/s) of the three acoustic branches for wave vector k (1/m),
// ordered slow to fast, with the cosine of the angle between each branch's
// polarisation and k (1 for P, 0 for S).
struct Branches {
  std::array<double, 3> speed, alignment;
};

Branches acoustic_branches(const Lattice& lat, const std::array<double, 3>& k) {
  const LatticeGrid& g = lat.grid;
  // Nodes 4 cells from every face: their forces do not feel the faces (a
  // force reaches two bars away through the neighbours' dilatation).
  const NodeRef probe[2] = {{NodeKind::Corner, g.nx / 2, g.ny / 2, g.nz / 2},
                            {NodeKind::Centre, g.nx / 2, g.ny / 2, g.nz / 2}};
  using Matrix6 = Eigen::Matrix<std::complex<double>, 6, 6>;
  Matrix6 d = Matrix6::Zero();
  for (int s = 0; s < 2; ++s) {
    for (int a = 0; a < 3; ++a) {
      std::array<ForceField, 2> response[2];  // [cos, sin][corner, centre]
      for (int phase = 0; phase < 2; ++phase) {
        const State st = displaced(lat, [&](const Vec3& x, NodeKind kind) {
          std::array<double, 3> u{};
          if (int(kind) == s) {
            const double arg = k[0] * x.x + k[1] * x.y + k[2] * x.z;
            u[a] = phase == 0 ? std::cos(arg) : std::sin(arg);
          }
          return u;
        });
        internal_forces(lat, st, Geometry::Linearised, response[phase][0], response[phase][1]);
      }
      for (int t = 0; t < 2; ++t) {
        const Vec3 x = lat.position(probe[t]);
        const std::complex<double> back =
            std::exp(std::complex<double>(0, -(k[0] * x.x + k[1] * x.y + k[2] * x.z)));
        const std::size_t slot = g.slot(probe[t]);
        const double m = lat.nodes(probe[t].kind).mass[slot];
        for (int b = 0; b < 3; ++b) {
          const std::complex<double> f(response[0][t][b][slot], response[1][t][b][slot]);
          d(3 * t + b, 3 * s + a) = -f * back / m;  // both masses rho L^3 / 2
        }
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(0.5 * (d + d.adjoint()));
  const double k_norm = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  Branches out{};
  for (int branch = 0; branch < 3; ++branch) {
    out.speed[branch] = std::sqrt(eig.eigenvalues()[branch]) / k_norm;
    // Acoustic: both sublattices move together; their sum is the polarisation.
    double p_norm = 0;
    std::complex<double> projection = 0;
    for (int c = 0; c < 3; ++c) {
      const std::complex<double> v =
          eig.eigenvectors()(c, branch) + eig.eigenvectors()(3 + c, branch);
      p_norm += std::norm(v);
      projection += v * k[c];
    }
    out.alignment[branch] = std::abs(projection) / (std::sqrt(p_norm) * k_norm);
  }
  return out;
}

std::array<double, 3> direction(int dir) {
  switch (dir) {
    case 0:
      return {1, 0, 0};
    case 1:
      return {std::numbers::sqrt2 / 2, std::numbers::sqrt2 / 2, 0};
    default:
      return {1 / std::numbers::sqrt3, 1 / std::numbers::sqrt3, 1 / std::numbers::sqrt3};
  }
}

std::array<double, 3> wave_vector(int dir, double wavelength) {
  std::array<double, 3> k = direction(dir);
  for (double& c : k) c *= 2 * std::numbers::pi / wavelength;
  return k;
}

const char* kDirectionName[3] = {"[100]", "[110]", "[111]"};

TEST(DilatationLattice, LongWavesTravelAtTheIsotropicSpeedsInEveryDirection) {
  for (const double nu : {0.3, 0.45}) {
    const Lattice lat = assemble(block(8, 8, 8, nu, true));
    const Lame l = lame(nu);
    const double v_s = std::sqrt(l.mu / kRho), v_p = std::sqrt((l.lambda + 2 * l.mu) / kRho);
    for (int dir = 0; dir < 3; ++dir) {
      // 2000 cells per wavelength: the dispersion is ~1e-7 there.
      const Branches b = acoustic_branches(lat, wave_vector(dir, 2000 * kCell));
      std::printf("nu %.2f %s: v_S %.6f %.6f (%.6f), v_P %.6f (%.6f) m/s\n", nu,
                  kDirectionName[dir], b.speed[0], b.speed[1], v_s, b.speed[2], v_p);
      EXPECT_NEAR(b.speed[0] / v_s, 1, 1e-5);
      EXPECT_NEAR(b.speed[1] / v_s, 1, 1e-5);
      EXPECT_NEAR(b.speed[2] / v_p, 1, 1e-5);
      EXPECT_LT(b.alignment[0], 1e-6);
      EXPECT_LT(b.alignment[1], 1e-6);
      EXPECT_GT(b.alignment[2], 1 - 1e-6);
    }
  }
}

TEST(DilatationLattice, BarsAloneSendShearWavesTooFastAlongTheAxes) {
  // The regression the dilatation term fixes: C44 = lambda, v_S[100] = sqrt(lambda / rho).
  const double nu = 0.3;
  const Lattice lat = assemble(block(8, 8, 8, nu, false));
  const Lame l = lame(nu);
  const Branches b = acoustic_branches(lat, wave_vector(0, 2000 * kCell));
  EXPECT_NEAR(b.speed[0] / std::sqrt(l.lambda / kRho), 1, 1e-5);
  EXPECT_GT(b.speed[0] / std::sqrt(l.mu / kRho), 1.2);
}

TEST(DilatationLattice, DispersionAtTenPointsPerShearWavelengthIsUnderOnePercent) {
  // At 10 cells per S wavelength the S waves are within 1 % (the research
  // note's zone scan: 0.996, 0.992, 0.996 along [100], [110], [111], the same
  // for any nu); the P wave of the same frequency has c_P / c_S times more
  // points per wavelength and is within 1 % too.
  for (const double nu : {0.3, 0.45}) {
    const Lattice lat = assemble(block(8, 8, 8, nu, true));
    const Lame l = lame(nu);
    const double v_s = std::sqrt(l.mu / kRho), v_p = std::sqrt((l.lambda + 2 * l.mu) / kRho);
    for (int dir = 0; dir < 3; ++dir) {
      const Branches s = acoustic_branches(lat, wave_vector(dir, 10 * kCell));
      const Branches p = acoustic_branches(lat, wave_vector(dir, 10 * kCell * v_p / v_s));
      std::printf("nu %.2f %s at 10 cells per S wavelength: v_S / theory %.4f %.4f, v_P %.4f\n", nu,
                  kDirectionName[dir], s.speed[0] / v_s, s.speed[1] / v_s, p.speed[2] / v_p);
      EXPECT_GT(s.speed[0] / v_s, 0.99);
      EXPECT_LT(s.speed[1] / v_s, 1.0);
      EXPECT_GT(p.speed[2] / v_p, 0.99);
      EXPECT_LT(p.speed[2] / v_p, 1.0);
    }
  }
}

TEST(DilatationLattice, StableStepOfAFreeBlockIsLargerThanTheBarsAlone) {
  // The research note's power iteration on a free block (face-corrected
  // weights): 0.512 and 0.271 L / sqrt(E / rho) at nu = 0.3 and 0.45, against
  // 0.475 and 0.213 for bars alone.
  const double l_over_c = kCell / std::sqrt(kE / kRho);
  const std::array<std::array<double, 3>, 2> expected = {
      {{0.3, 0.512, 0.475}, {0.45, 0.271, 0.213}}};
  for (const auto& [nu, with_term, bars_only] : expected) {
    const double dt = estimate_stability(assemble(block(8, 8, 8, nu, true))).dt_limit / l_over_c;
    const double dt_bars =
        estimate_stability(assemble(block(8, 8, 8, nu, false))).dt_limit / l_over_c;
    std::printf("nu %.2f: dt_limit %.4f (note %.3f), bars alone %.4f (note %.3f) L/c\n", nu, dt,
                with_term, dt_bars, bars_only);
    EXPECT_NEAR(dt, with_term, 0.01 * with_term);
    EXPECT_NEAR(dt_bars, bars_only, 0.01 * bars_only);
  }
}

}  // namespace
}  // namespace ldem
