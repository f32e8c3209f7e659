// SPDX-License-Identifier: Apache-2.0
// The bilinear bar law (SPEC 2.3) against its definition, along a strain
// history that loads, unloads, reloads, compresses and breaks; and the
// dissipated energy against the work integral of the force and G_f A*.
#include "solver/bar_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lattice/bar_strength.hpp"

namespace ldem {
namespace {

// The envelope of Fig. 1(b) in units of k L0: rising to eps_p, falling to 0 at eps_r.
double envelope(double eps, double eps_p, double eps_r) {
  if (eps <= eps_p) return eps;
  if (eps >= eps_r) return 0.0;
  return eps_p * (eps_r - eps) / (eps_r - eps_p);
}

// The force the law must give after the largest strain `kappa`: compression
// linear elastic; tension on the secant through the envelope point at kappa.
double expected_force(double eps, double kappa, double eps_p, double eps_r) {
  if (eps <= 0) return eps;
  if (kappa <= eps_p) return eps;
  return envelope(kappa, eps_p, eps_r) / kappa * eps;
}

// A piecewise-linear strain path through `vertices`, walked in `per_leg` equal steps per leg.
std::vector<double> path(const std::vector<double>& vertices, int per_leg) {
  std::vector<double> out{vertices.front()};
  for (std::size_t v = 1; v < vertices.size(); ++v) {
    for (int s = 1; s <= per_leg; ++s) {
      out.push_back(vertices[v - 1] + (vertices[v] - vertices[v - 1]) * s / per_leg);
    }
  }
  return out;
}

struct Walk {
  double work = 0;  // integral of F d eps (units of k L0^2)
  double kappa = 0;
  double last_force = 0;
  double max_force_error = 0;
};

// Walks the law along a path: force at every point against expected_force,
// and the work by the trapezoid rule (exact here: the force is linear on
// every step, because every kink of the path lies on a step boundary).
Walk walk(const std::vector<double>& strains, double eps_p, double eps_r) {
  Walk w;
  double previous_force = 0, previous_eps = 0;
  for (double eps : strains) {
    w.kappa = std::max(w.kappa, eps);
    const double force = bar_stress_ratio(eps, w.kappa, eps_p, eps_r);
    w.max_force_error =
        std::max(w.max_force_error, std::abs(force - expected_force(eps, w.kappa, eps_p, eps_r)));
    w.work += 0.5 * (force + previous_force) * (eps - previous_eps);
    previous_force = force;
    previous_eps = eps;
  }
  w.last_force = previous_force;
  return w;
}

constexpr double kEpsP = 1.5e-4, kEpsR = 1.377e-3;

TEST(BarLaw, SecantRatioIsOneThenFallsToZero) {
  EXPECT_EQ(secant_ratio(0.0, kEpsP, kEpsR), 1.0);
  EXPECT_EQ(secant_ratio(kEpsP, kEpsP, kEpsR), 1.0);
  EXPECT_EQ(secant_ratio(kEpsR, kEpsP, kEpsR), 0.0);
  EXPECT_EQ(secant_ratio(1.0, kEpsP, kEpsR), 0.0);
  const double mid = 0.5 * (kEpsP + kEpsR);
  // Halfway down the softening branch the force is half the peak, at strain mid.
  EXPECT_NEAR(secant_ratio(mid, kEpsP, kEpsR) * mid, 0.5 * kEpsP, 1e-18);
}

TEST(BarLaw, FollowsTheBilinearLawThroughLoadUnloadReloadAndCompression) {
  const double soft = kEpsP + 0.25 * (kEpsR - kEpsP);  // a point on the softening branch
  // Load into softening, unload to compression, reload past the old maximum,
  // unload again, compress, and pull to breaking and beyond.
  // Zero strain, eps_p and the old maxima are vertices, so that no step
  // straddles a kink of the law.
  const double mid = kEpsP + 0.5 * (kEpsR - kEpsP);
  const std::vector<double> vertices{0,          0.5 * kEpsP, 0,     kEpsP,     soft, 0,
                                     -2 * kEpsP, 0,           soft,  mid,       0,    -kEpsP,
                                     0,          mid,         kEpsR, 2 * kEpsR, 0};
  const Walk w = walk(path(vertices, 1000), kEpsP, kEpsR);
  EXPECT_LE(w.max_force_error, 1e-12 * kEpsP);
  EXPECT_EQ(w.kappa, 2 * kEpsR);
  EXPECT_EQ(w.last_force, 0.0);
  // Broken and unloaded: all the work was dissipated, eps_p eps_r / 2 (k L0^2 units).
  EXPECT_NEAR(w.work, 0.5 * kEpsP * kEpsR, 1e-9 * 0.5 * kEpsP * kEpsR);
  EXPECT_EQ(dissipated_ratio(w.kappa, kEpsP, kEpsR), 0.5 * kEpsP * kEpsR);
}

TEST(BarLaw, DissipationBeforeBreakingIsTheWorkLessTheSecantEnergy) {
  const double soft = kEpsP + 0.6 * (kEpsR - kEpsP);
  const Walk w = walk(path({0, kEpsP, soft, 0.3 * kEpsP, soft, 0}, 2000), kEpsP, kEpsR);
  // Unloaded to zero strain: nothing stored, so the work is all dissipated.
  const double expected = dissipated_ratio(soft, kEpsP, kEpsR);
  EXPECT_NEAR(w.work, expected, 1e-9 * expected);
  EXPECT_GT(expected, 0.0);
  EXPECT_LT(expected, 0.5 * kEpsP * kEpsR);
  // Below the peak strain nothing is dissipated.
  const Walk elastic = walk(path({0, kEpsP, -kEpsP, 0}, 1000), kEpsP, kEpsR);
  EXPECT_NEAR(elastic.work, 0.0, 1e-20);
  EXPECT_EQ(dissipated_ratio(kEpsP, kEpsP, kEpsR), 0.0);
}

// Eq. 7 and 12 make a broken bar dissipate exactly G_f A*, for either kind.
TEST(BarLaw, BrokenBarDissipatesGfTimesFractureArea) {
  MaterialModel ground{"ground", 0.33e9, 0.25, 1750, 0.0};
  const double l = 0.5, d_eq = 50 / (0.33e9 * 1.5e-4 * 1.5e-4);  // Eq. 12 from the paper's values
  const BarDamageConstants c = bar_damage_constants(ground, d_eq, l);
  const BarStiffnessFactors f = bar_stiffness_factors(0.25);
  for (int family : {int(kEdgeX), int(kDiagonal0)}) {
    const bool diagonal = family == kDiagonal0;
    const double l0 = diagonal ? std::sqrt(3.0) / 2 * l : l;
    const double k =
        (diagonal ? f.diagonal : f.longitudinal) * ground.young_modulus * l;  // E A / L0
    for (double gf : {5.0, 50.0, 180.0}) {
      const double eps_p = std::sqrt(gf / (ground.young_modulus * d_eq));
      const double eps_r =
          eps_p * (diagonal ? c.rupture_factor_diagonal : c.rupture_factor_longitudinal);
      const Walk w = walk(path({0, eps_p, eps_r, 1.5 * eps_r, 0}, 4000), eps_p, eps_r);
      const double dissipated = k * l0 * l0 * w.work;
      const double expected = gf * fracture_area(family, l);
      EXPECT_NEAR(dissipated, expected, 1e-9 * expected) << "family " << family << " G_f " << gf;
    }
  }
  // SPEC 4: the paper's Section 4 values give eps_r = 1.38e-3 and 1.63e-3.
  EXPECT_NEAR(1.5e-4 * c.rupture_factor_longitudinal, 1.38e-3, 0.005e-3);
  EXPECT_NEAR(1.5e-4 * c.rupture_factor_diagonal, 1.63e-3, 0.005e-3);
  EXPECT_NEAR(c.area_ratio_longitudinal, 0.341, 0.0005);
  EXPECT_NEAR(c.area_ratio_diagonal, 0.350, 0.0005);
}

// The damage update's one-division form against the two closed forms, over
// the elastic, softening and broken ranges (softening: ~1e-16 relative).
TEST(BarLaw, SofteningTermsFromOneDivisionMatchTheClosedForms) {
  const double ep = 1.5e-4, er = 1.38e-3;
  for (double kappa : {0.0, 0.5 * ep, ep, 1.01 * ep, 3e-4, 7e-4, 0.999 * er, er, 2 * er}) {
    const SofteningTerms t = softening_terms(kappa, ep, er);
    EXPECT_NEAR(t.secant_ratio, secant_ratio(kappa, ep, er), 1e-15) << kappa;
    if (kappa > ep) {
      EXPECT_NEAR(t.slope / softening_dissipation_slope(ep, er), 1.0, 1e-14) << kappa;
      EXPECT_NEAR(dissipated_ratio(kappa, ep, er, t.slope), dissipated_ratio(kappa, ep, er),
                  1e-14 * ep * er)
          << kappa;
    }
  }
}

}  // namespace
}  // namespace ldem
