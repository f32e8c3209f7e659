// SPDX-License-Identifier: Apache-2.0
// The dilatation lattice in time (docs/poisson.md): an exact potential with
// central forces, so the central-difference step conserves energy (to
// round-off with linear bars) and angular momentum (exactly, with nonlinear
// geometry); damage of its nodes dissipates and the ledger stays closed; and
// a Rayleigh wave on a free surface travels at the root of the Rayleigh
// equation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "run/run.hpp"
#include "solver/damage_update.hpp"
#include "solver/simulation.hpp"
#include "support/lattice_nodes.hpp"
#include "support/model_builder.hpp"
#include "support/signal_delay.hpp"

namespace ldem {
namespace {

constexpr double kE = 0.33e9, kRho = 1750, kCell = 0.5;

std::unique_ptr<Simulation> free_block(const Model& m) {
  auto created = Simulation::create(m, testing::prepared(m), {});
  EXPECT_TRUE(created.ok()) << created.status().to_string();
  return std::move(created).value();
}

// A random displacement of every node (strains ~ `strain`) and, with `spin`,
// a rigid rotation about an axis through the block, as the initial state.
void set_random_state(Simulation& sim, double strain, double spin) {
  State s = sim.state();
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> u(-strain * kCell, strain * kCell);
  const Vec3 c{1.0, 1.0, 1.0};
  testing::for_each_node(sim.lattice(), [&](const NodeRef& node, std::size_t slot, const Vec3& x) {
    NodeState& n = s.nodes(node.kind);
    for (int a = 0; a < 3; ++a) n.u[a][slot] = u(rng);
    // omega = spin (1, 2, 3) / |.|, v = omega x (x - c).
    const double w[3] = {spin * 0.267, spin * 0.535, spin * 0.802};
    const double r[3] = {x.x - c.x, x.y - c.y, x.z - c.z};
    n.v[0][slot] = w[1] * r[2] - w[2] * r[1];
    n.v[1][slot] = w[2] * r[0] - w[0] * r[2];
    n.v[2][slot] = w[0] * r[1] - w[1] * r[0];
  });
  sim.set_state(std::move(s));
}

// sum m (X + u^n) x v^{n+1/2}, conserved by the step when every force is
// central and acts along the current bar (x^n x F^n sums to zero).
std::array<double, 3> angular_momentum(const Simulation& sim) {
  std::array<double, 3> total{};
  testing::for_each_node(sim.lattice(), [&](const NodeRef& node, std::size_t slot, const Vec3& x0) {
    const NodeState& n = sim.state().nodes(node.kind);
    const double m = sim.lattice().nodes(node.kind).mass[slot];
    const double x[3] = {x0.x + n.u[0][slot], x0.y + n.u[1][slot], x0.z + n.u[2][slot]};
    const double v[3] = {n.v[0][slot], n.v[1][slot], n.v[2][slot]};
    total[0] += m * (x[1] * v[2] - x[2] * v[1]);
    total[1] += m * (x[2] * v[0] - x[0] * v[2]);
    total[2] += m * (x[0] * v[1] - x[1] * v[0]);
  });
  return total;
}

double norm(const std::array<double, 3>& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

TEST(DilatationDynamics, LinearFreeBlockConservesEnergyToRoundOff) {
  for (const double nu : {0.1, 0.3, 0.45}) {
    Model m = testing::box_model(4, 3, 5, kCell, kE, nu, kRho);
    m.geometry = Geometry::Linearised;
    auto sim = free_block(m);
    set_random_state(*sim, 1e-4, 0);
    double e0 = 0, worst = 0;
    for (int n = 0; n < 3000; ++n) {
      sim->compute_step();
      const double e = sim->kinetic_energy() + sim->mixed_elastic_energy();
      if (n == 0) e0 = e;
      worst = std::max(worst, std::abs(e / e0 - 1));
      sim->commit_step();
    }
    std::printf("nu %.2f: linear, 3000 steps: max |E/E0 - 1| = %.2e\n", nu, worst);
    EXPECT_LT(worst, 1e-10) << nu;
  }
}

TEST(DilatationDynamics, SpinningDeformedBlockConservesAngularMomentumExactly) {
  // Finite strains (1e-2) and a fast spin: the nonlinear forces rotate with
  // the bars. Angular momentum changes only by round-off (1e-13 of it);
  // the energy of the nonlinear step is conserved to O(dt^2), bounded.
  const double nu = 0.45;
  Model m = testing::box_model(3, 3, 3, kCell, kE, nu, kRho);
  auto sim = free_block(m);
  set_random_state(*sim, 1e-2, 200.0);
  std::array<double, 3> l0{};
  double e0 = 0, worst_l = 0, worst_e = 0;
  for (int n = 0; n < 5000; ++n) {
    sim->compute_step();
    const std::array<double, 3> l = angular_momentum(*sim);
    const double e = sim->kinetic_energy() + sim->mixed_elastic_energy();
    if (n == 0) {
      l0 = l;
      e0 = e;
    }
    const std::array<double, 3> d{l[0] - l0[0], l[1] - l0[1], l[2] - l0[2]};
    worst_l = std::max(worst_l, norm(d) / norm(l0));
    worst_e = std::max(worst_e, std::abs(e / e0 - 1));
    sim->commit_step();
  }
  std::printf("nu %.2f: nonlinear spin, 5000 steps: |L - L0| / |L0| <= %.2e, |E/E0 - 1| <= %.2e\n",
              nu, worst_l, worst_e);
  EXPECT_LT(worst_l, 1e-12);
  EXPECT_LT(worst_e, 1e-2);
}

// A bar in tension with the dilatation term on, pulled until it breaks: the
// ledger's fracture energy exceeds the bars' own by what the nodes' softened
// dilatation lost, never decreases, and the balance closes (bars alone close
// it to 7e-4 of the work at nu = 0.3 with this set-up; the nodes' mixed-form
// booking keeps it there).
void pull_apart(double nu) {
  constexpr std::uint32_t kLength = 8, kSide = 2;
  constexpr double kRamp = 0.1, kEnd = 0.16, kPull = 2e-3;
  Model m = testing::box_model(kLength, kSide, kSide, kCell, kE, nu, kRho);
  m.materials[0].damage = DamageModel{50, 0.3, 6.73, {0.5, 0.5, 0.5}, 11};
  m.materials[0].damping_ratio = 0.3;
  m.reference_frequency = 100;
  m.faces[int(Face::XMin)] = BoundaryKind::Fixed;
  const TimeFunction ramp(Tabulated{{0, kRamp}, {0, 1}});
  for (std::uint32_t k = 0; k <= kSide; ++k) {
    for (std::uint32_t j = 0; j <= kSide; ++j) {
      m.excitations.push_back(
          {"pull", kPull, ramp,
           PrescribedDisplacementTarget{{kLength * kCell, j * kCell, k * kCell}, Axis::X, {}}});
    }
  }
  m.stages.push_back({"", 0, kEnd});
  m.end_time = kEnd;
  auto sim = free_block(m);
  ASSERT_TRUE(sim->lattice().has_dilatation());
  double last_fracture = 0, worst_decrease = 0, max_work = 0, max_residual = 0;
  for (std::uint64_t n = 0; n < sim->time_step().steps; ++n) {
    sim->compute_step();
    const EnergyLedger& l = sim->ledger();
    worst_decrease = std::max(worst_decrease, last_fracture - l.fracture);
    last_fracture = l.fracture;
    const double residual = l.external_work - (sim->kinetic_energy() + sim->mixed_elastic_energy() +
                                               l.damping + l.absorbed + l.fracture);
    max_work = std::max(max_work, std::abs(l.external_work));
    max_residual = std::max(max_residual, std::abs(residual));
    sim->commit_step();
  }
  const double bars = dissipated_energy(sim->lattice(), sim->state().damage);
  std::printf(
      "nu %.2f: fracture %.4e J (bars %.4e J, nodes' dilatation %.4e J), residual %.2e of %.4e J\n",
      nu, last_fracture, bars, last_fracture - bars, max_residual, max_work);
  EXPECT_EQ(worst_decrease, 0.0);
  EXPECT_GT(bars, 0);
  EXPECT_GT(last_fracture - bars, 1e-3 * bars);  // the nodes' share is there
  EXPECT_LT(max_residual, 1e-3 * max_work);
}

TEST(DilatationDynamics, DamagedNodesDissipateAndTheLedgerCloses) {
  pull_apart(0.3);
  pull_apart(0.4);
}

// --- Rayleigh waves ----------------------------------------------------------

std::vector<double> vertical(const ProbeRecord& p) {
  std::vector<double> z(p.displacement.size());
  for (std::size_t n = 0; n < z.size(); ++n) z[n] = p.displacement[n][2];
  return z;
}

// The history around its largest excursion, zero elsewhere.
std::vector<double> window(const std::vector<double>& v, long half_width) {
  long peak = 0;
  for (long n = 0; n < long(v.size()); ++n) {
    if (std::abs(v[n]) > std::abs(v[peak])) peak = n;
  }
  std::vector<double> w(v.size(), 0.0);
  for (long n = std::max(0L, peak - half_width); n < std::min(long(v.size()), peak + half_width);
       ++n) {
    w[n] = v[n];
  }
  return w;
}

class QuietObserver : public RunObserver {};

// Plane strain: one cell thick between symmetry faces, a free surface on top,
// dashpots elsewhere. A vertical Ricker line load sends a Rayleigh wave of
// `cells` cells per wavelength lambda along the surface; its speed is the
// distance between two surface receivers (2 and 5.5 lambda from the source)
// over the delay of the windowed vertical displacement. The box is 10 lambda
// long and 2.5 deep: the bottom's reflections reach the far receiver after
// the Rayleigh wave's window.
double rayleigh_speed(double nu, std::uint32_t cells, double* theory) {
  const double lambda = cells * kCell;
  const std::uint32_t length = 10 * cells, depth = cells * 5 / 2;
  const double source = 1.5 * lambda, near = 3.5 * lambda, far = 7 * lambda, top = depth * kCell;
  Model m = testing::box_model(length, 1, depth, kCell, kE, nu, kRho);
  m.faces.fill(BoundaryKind::Absorbing);
  m.faces[int(Face::YMin)] = m.faces[int(Face::YMax)] = BoundaryKind::Symmetry;
  m.faces[int(Face::ZMax)] = BoundaryKind::Free;
  m.absorbing_layer = {};  // dashpots only: the receivers stay clear of any layer
  const double v_r = m.materials[0].rayleigh_wave_speed();
  *theory = v_r / m.materials[0].s_wave_speed();
  const double f = v_r / lambda;
  for (const double y : {0.0, kCell}) {
    m.excitations.push_back({"line", 1e4, TimeFunction(Ricker{f, 1.5 / f}),
                             PointForceTarget{{source, y, top}, Axis::Z}});
  }
  m.outputs.probe_interval = 0;
  m.outputs.probes.push_back({"near", {near, 0, top}});
  m.outputs.probes.push_back({"far", {far, 0, top}});
  m.end_time = 1.5 / f + (far - source) / v_r + 1.5 / f;
  m.outputs.energy_interval = m.end_time;
  QuietObserver observer;
  RunRequest request;
  request.model = &m;
  auto out = run(request, observer);
  EXPECT_TRUE(out.ok()) << out.status().to_string();
  if (!out.ok()) return 0;
  const RunRecords& r = out.value().records;
  const long half_width = long(1.2 / f / out.value().info.dt);
  const double lag = testing::delay_in_samples(window(vertical(r.probes[0]), half_width),
                                               window(vertical(r.probes[1]), half_width));
  const double distance = r.probes[1].node.position.x - r.probes[0].node.position.x;
  return distance / (lag * out.value().info.dt) / m.materials[0].s_wave_speed();
}

TEST(DilatationDynamics, RayleighWaveTravelsAtTheRootOfTheRayleighEquation) {
  // c_R / c_S = 0.9194, 0.9274, 0.9490 at nu = 0.25, 0.3, 0.45. Measured
  // here at 20 cells per wavelength: -0.47, -0.53, -0.88 %; at 40: -0.29,
  // -0.33, -0.62 % (the bars-only nu = 0.25 lattice shows the same slow
  // bias: the lattice's dispersion, its surface layer and the receivers'
  // near field). 1 % bounds it at 20 cells per wavelength.
  for (const auto& [nu, expected] : {std::pair{0.25, 0.9194}, {0.3, 0.9274}, {0.45, 0.9490}}) {
    double theory = 0;
    const double measured = rayleigh_speed(nu, 20, &theory);
    std::printf("nu %.2f: c_R / c_S measured %.4f, Rayleigh equation %.4f (%+.2f %%)\n", nu,
                measured, theory, 100 * (measured / theory - 1));
    EXPECT_NEAR(theory, expected, 5e-5);
    EXPECT_NEAR(measured / theory, 1, 0.01) << nu;
  }
}

}  // namespace
}  // namespace ldem
