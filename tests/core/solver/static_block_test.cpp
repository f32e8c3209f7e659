// SPDX-License-Identifier: Apache-2.0
// The lattice's static stiffness against elasticity (SPEC 2.1): a block under
// uniaxial tension, solved for K u = f by conjugate gradients on the kernel's
// own linearised force routine, gives back E and nu.
#include <gtest/gtest.h>
#include <omp.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "loads/nodal_loads.hpp"
#include "solver/lattice_kernel.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

// The free DOFs of both node kinds, and vectors over them stored in the
// lattice's slot layout (ghost and held DOFs stay zero).
class FreeDofs {
 public:
  explicit FreeDofs(const Lattice& lattice) : lattice_(lattice) {}

  State zero() const {
    State s;
    s.corners.resize(lattice_.grid.corner_slots());
    s.centres.resize(lattice_.grid.centre_slots());
    return s;
  }
  bool is_free(NodeKind kind, int axis, std::size_t slot) const {
    const NodeTable& t = lattice_.nodes(kind);
    return t.mass[slot] > 0 && !t.fixed[axis][slot];
  }
  // Calls f(kind, axis, slot) for every free DOF.
  template <typename F>
  void for_each(F&& f) const {
    for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
      const std::size_t slots = lattice_.nodes(kind).mass.size();
      for (int a = 0; a < 3; ++a) {
        for (std::size_t s = 0; s < slots; ++s) {
          if (is_free(kind, a, s)) f(kind, a, s);
        }
      }
    }
  }
  double dot(const State& x, const State& y) const {
    double sum = 0;
    for_each(
        [&](NodeKind k, int a, std::size_t s) { sum += x.nodes(k).u[a][s] * y.nodes(k).u[a][s]; });
    return sum;
  }
  // y += alpha x over the free DOFs.
  void axpy(double alpha, const State& x, State& y) const {
    for_each([&](NodeKind k, int a, std::size_t s) {
      y.nodes(k).u[a][s] += alpha * x.nodes(k).u[a][s];
    });
  }
  // K x = -F_int(x) on the free DOFs (linearised bars, so K is the stiffness).
  State stiffness_times(const State& x) const {
    ForceField fc, fz;
    internal_forces(lattice_, x, Geometry::Linearised, fc, fz);
    State y = zero();
    for_each([&](NodeKind k, int a, std::size_t s) {
      y.nodes(k).u[a][s] = -(k == NodeKind::Corner ? fc : fz)[a][s];
    });
    return y;
  }

 private:
  const Lattice& lattice_;
};

// Conjugate gradients for K u = f from u = 0, to |f - K u| <= tolerance |f|.
State solve(const FreeDofs& dofs, const State& f, double tolerance, int* iterations) {
  State u = dofs.zero(), r = dofs.zero();
  dofs.axpy(1.0, f, r);  // held DOFs stay zero in every vector
  State p = r;
  double rr = dofs.dot(r, r);
  const double stop = tolerance * tolerance * rr;
  int it = 0;
  for (; it < 10000 && rr > stop; ++it) {
    const State kp = dofs.stiffness_times(p);
    const double alpha = rr / dofs.dot(p, kp);
    dofs.axpy(alpha, p, u);
    dofs.axpy(-alpha, kp, r);
    const double rr_new = dofs.dot(r, r);
    const double beta = rr_new / rr;
    rr = rr_new;
    State next = r;
    dofs.axpy(beta, p, next);
    p = std::move(next);
  }
  *iterations = it;
  // The true residual, not the recurrence's.
  State residual = dofs.zero();
  dofs.axpy(1.0, f, residual);
  dofs.axpy(-1.0, dofs.stiffness_times(u), residual);
  EXPECT_LE(std::sqrt(dofs.dot(residual, residual) / dofs.dot(f, f)), 10 * tolerance);
  return u;
}

struct Moduli {
  double young_modulus = 0, poisson_ratio = 0;
};

// A free block of n x n x 2n cells pulled by sigma on both z faces, held only
// by statically determinate supports at mid-height, away from the loads (one
// corner node in x, y, z, a second in y, z, a third in z: six reactions for
// the six rigid motions, all zero under the self-equilibrated load). E and nu
// come from face means of displacement, weighted by tributary area so that a
// uniform field gives its own value.
//
// A whole block rather than an octant with symmetry faces keeps this test
// independent of those faces (symmetry_test.cpp checks them; a 6 x 6 x 10
// octant gives the whole 12 x 12 x 20 block's E -4.6 % and nu +4.0 %).
Moduli stretch_block(std::uint32_t n, double poisson_ratio = 0.25) {
  const std::uint32_t nx = n, ny = n, nz = 2 * n;
  constexpr double l = 0.5, sigma = 1e6;  // m, Pa of tension
  const double width = nx * l, height = nz * l;
  Model m = testing::box_model(nx, ny, nz, l, 0.33e9, poisson_ratio);
  auto support = [&m](Vec3 p, std::array<bool, 3> fixed) {
    m.constraints.push_back({false, {p, p}, fixed});
  };
  support({0, 0, height / 2}, {true, true, true});
  support({width, 0, height / 2}, {false, true, true});
  support({0, width, height / 2}, {false, false, true});
  // Negative pressure pulls; a Constant time function is 1 from t = 0.
  for (Face face : {Face::ZMin, Face::ZMax}) {
    const double z = face == Face::ZMax ? height : 0;
    m.excitations.push_back({"pull", -sigma, TimeFunction(Constant{0}),
                             PressureTarget{face, {{0, 0, z}, {width, width, z}}}});
  }
  const Lattice lattice = assemble(m);
  const FreeDofs dofs(lattice);

  State f = dofs.zero();
  double pull = 0;
  for (const ForcedDof& d : build_nodal_loads(m, lattice).forced) {
    for (const ForcedDof::Term& t : d.terms) {
      const double force = t.weight * m.excitations[t.excitation].time_function(0);
      EXPECT_TRUE(dofs.is_free(d.dof.kind, d.dof.axis, d.dof.slot));  // no load on a support
      f.nodes(d.dof.kind).u[d.dof.axis][d.dof.slot] += force;
      if (force > 0) pull += force;
    }
  }
  EXPECT_NEAR(pull, sigma * width * width, 1e-9 * sigma * width * width);

  int iterations = 0;
  const State u = solve(dofs, f, 1e-10, &iterations);

  const LatticeGrid& g = lattice.grid;
  auto tributary = [](std::uint32_t i, std::uint32_t last) {
    return i == 0 || i == last ? 0.5 : 1.0;
  };
  // Area-weighted mean of u[axis] over the corner nodes of a face.
  auto face_mean = [&](Face face, int axis) {
    double sum = 0, area = 0;
    for (std::uint32_t k = 0; k <= nz; ++k) {
      for (std::uint32_t j = 0; j <= ny; ++j) {
        for (std::uint32_t i = 0; i <= nx; ++i) {
          const std::array<std::uint32_t, 3> c{i, j, k}, last{nx, ny, nz};
          const int normal = face_axis(face);
          if (c[normal] != (face_is_max(face) ? last[normal] : 0)) continue;
          double w = 1;
          for (int a = 0; a < 3; ++a) {
            if (a != normal) w *= tributary(c[a], last[a]);
          }
          sum += w * u.corners.u[axis][g.corner_slot(i, j, k)];
          area += w;
        }
      }
    }
    return sum / area;
  };
  const double strain_z = (face_mean(Face::ZMax, 2) - face_mean(Face::ZMin, 2)) / height;
  const double strain_x = (face_mean(Face::XMax, 0) - face_mean(Face::XMin, 0)) / width;
  const double strain_y = (face_mean(Face::YMax, 1) - face_mean(Face::YMin, 1)) / width;
  EXPECT_NEAR(strain_x, strain_y, 1e-9 * std::abs(strain_x));  // the block is square
  const Moduli measured{sigma / strain_z, -strain_x / strain_z};
  std::printf(
      "%2u x %2u x %2u cells: CG %3d iterations; E %.5g Pa (%+.2f %%), nu %.5f (%+.2f %%)\n", nx,
      ny, nz, iterations, measured.young_modulus,
      100 * (measured.young_modulus / m.materials[0].young_modulus - 1), measured.poisson_ratio,
      100 * (measured.poisson_ratio / m.materials[0].poisson_ratio - 1));
  return measured;
}

TEST(StaticBlock, UniaxialTensionRecoversYoungsModulusWithinOnePercentAndPoissonsRatioWithinTwo) {
  // A few hundred force products on at most 20k DOFs: one thread is faster
  // than a parallel region per product (and the kernel's bits do not depend
  // on the thread count).
  omp_set_num_threads(1);
  const MaterialModel ground = testing::box_model(1, 1, 1).materials[0];  // the blocks' material
  const Moduli small = stretch_block(6), large = stretch_block(12);
  // The face means see the free faces' boundary layer: a cell on a free face
  // lacks the outer half of the centre bars a cell inside the body has, so the
  // skin is softer, and E comes out low and nu high by about 0.5 L/W each (W
  // the width): 8 % for the small block. The deviation is first order in L/W,
  // so doubling the block halves it (to within a remainder a few per cent of
  // it at these sizes).
  const double e_small = small.young_modulus / ground.young_modulus - 1;
  const double e_large = large.young_modulus / ground.young_modulus - 1;
  const double nu_small = small.poisson_ratio / ground.poisson_ratio - 1;
  const double nu_large = large.poisson_ratio / ground.poisson_ratio - 1;
  EXPECT_NEAR(e_small / e_large, 2.0, 0.2);
  EXPECT_NEAR(nu_small / nu_large, 2.0, 0.2);
  // Removing the first-order term (Richardson: 2 X(12) - X(6)) leaves the
  // bulk lattice, whose moduli are E and nu exactly (SPEC 2.1), plus the
  // higher-order remainder: 0.30 % for both here, and 0.13 % when blocks of 12
  // and 24 are extrapolated instead. It shrinks with size, and 1 % and 2 %
  // are over three and six times what is left.
  const double e_bulk = 2 * large.young_modulus - small.young_modulus;
  const double nu_bulk = 2 * large.poisson_ratio - small.poisson_ratio;
  std::printf("extrapolated to an infinite block: E %.5g Pa (%+.2f %%), nu %.5f (%+.2f %%)\n",
              e_bulk, 100 * (e_bulk / ground.young_modulus - 1), nu_bulk,
              100 * (nu_bulk / ground.poisson_ratio - 1));
  EXPECT_NEAR(e_bulk / ground.young_modulus, 1.0, 0.01);
  EXPECT_NEAR(nu_bulk / ground.poisson_ratio, 1.0, 0.02);
}

TEST(StaticBlock, DilatationLatticeRecoversYoungsModulusAndPoissonsRatioForSoils) {
  // The same extrapolation for the dilatation lattice (docs/poisson.md) at
  // nu = 0.3 and 0.45: the bulk lattice is exactly isotropic
  // (dilatation_test), so what is left is the skin's higher-order remainder.
  omp_set_num_threads(1);
  for (const double nu : {0.3, 0.45}) {
    const Moduli small = stretch_block(6, nu), large = stretch_block(12, nu);
    const double e_bulk = 2 * large.young_modulus - small.young_modulus;
    const double nu_bulk = 2 * large.poisson_ratio - small.poisson_ratio;
    std::printf("nu %.2f, extrapolated: E %.5g Pa (%+.2f %%), nu %.5f (%+.2f %%)\n", nu, e_bulk,
                100 * (e_bulk / 0.33e9 - 1), nu_bulk, 100 * (nu_bulk / nu - 1));
    EXPECT_NEAR(e_bulk / 0.33e9, 1.0, 0.01) << nu;
    EXPECT_NEAR(nu_bulk / nu, 1.0, 0.02) << nu;
  }
}

}  // namespace
}  // namespace ldem
