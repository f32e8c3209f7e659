// SPDX-License-Identifier: Apache-2.0
// Plane-wave speeds of the lattice against Eq. 14 (v_P) and Eq. 15 (v_S), in a
// long column whose side conditions make the motion exactly one-dimensional.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "run/run.hpp"
#include "support/model_builder.hpp"
#include "support/signal_delay.hpp"

namespace ldem {
namespace {

constexpr double kCell = 0.5;          // m
constexpr std::uint32_t kCells = 240;  // along z: 120 m
constexpr double kTop = kCells * kCell;
// Probes on the column's axis (a corner node), 20 m and 70 m below the top.
constexpr double kShallow = kTop - 20, kDeep = kTop - 70;

class QuietObserver : public RunObserver {};

RunOutcome run_in_memory(const Model& m) {
  QuietObserver observer;
  RunRequest request;
  request.model = &m;
  request.threads = 1;  // a few thousand nodes: one thread is fastest
  auto out = run(request, observer);
  EXPECT_TRUE(out.ok()) << out.status().to_string();
  return out.ok() ? std::move(out).value() : RunOutcome{};
}

// A 2 x 2 x 240 column, fixed at the bottom, every step probed. The Ricker
// wavelet's peak frequency puts 40 cells in a wavelength of the wave under
// test (P or S); its highest significant frequency (2.5 f) still has 16.
Model column(bool shear, double poisson_ratio, double* peak_frequency) {
  Model m = testing::box_model(2, 2, kCells, kCell, 0.33e9, poisson_ratio);
  m.faces[int(Face::ZMin)] = BoundaryKind::Fixed;
  const double speed = shear ? m.materials[0].s_wave_speed() : m.materials[0].p_wave_speed();
  *peak_frequency = speed / (40 * kCell);
  m.outputs.probe_interval = 0;
  m.outputs.probes.push_back({"shallow", {kCell, kCell, kShallow}});
  m.outputs.probes.push_back({"deep", {kCell, kCell, kDeep}});
  // The pulse has passed the deep probe (delay 1.5/f, then about 1.2/f of
  // displacement after arrival) before the bottom's reflection, which
  // travels 170 m to it, comes back.
  m.end_time = 2.7 / *peak_frequency + 75 / speed;
  EXPECT_LT(m.end_time, 0.3 / *peak_frequency + (kTop + kDeep) / speed);
  m.outputs.energy_interval = m.end_time;  // energies are not under test
  return m;
}

std::vector<double> component(const ProbeRecord& p, int axis) {
  std::vector<double> c(p.displacement.size());
  for (std::size_t n = 0; n < c.size(); ++n) c[n] = p.displacement[n][axis];
  return c;
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Speed from the delay between the probes' histories of one displacement
// component; the distance is between the nodes actually recorded.
double measured_speed(const RunOutcome& out, int axis, double dt) {
  const ProbeRecord& shallow = out.records.probes[0];
  const ProbeRecord& deep = out.records.probes[1];
  const double distance = shallow.node.position.z - deep.node.position.z;
  EXPECT_DOUBLE_EQ(distance, kShallow - kDeep);
  return distance /
         (testing::delay_in_samples(component(shallow, axis), component(deep, axis)) * dt);
}

// Tolerance of both speed tests. The delay is that of the displacement
// pulse, whose spectrum |U|^2 peaks at f/sqrt(2) (the integral of a Ricker
// pressure), i.e. at 57 cells per wavelength. At that wavelength the
// lattice's group velocity is below the long-wave speed by 0.11 % for P (the
// chain of corner and centre planes, omega^2 mu = 4 K1 sin^2(qh/2) + 4 K2
// sin^2(qh), h = L/2, K1 = 0.8 E/L and K2 = 0.4 E/L per unit area) and by
// 0.04 % for S (diagonals only: v_g = v cos(qh/2)); central differences
// speed waves up by (omega dt)^2/24 < 1e-4; the parabolic interpolation of a
// correlation peak 60 samples wide is good to far below a sample in ~200.
// So 1 % is five to ten times the deviation expected.
constexpr double kSpeedTolerance = 0.01;

void p_wave(double nu) {
  double f = 0;
  Model m = column(false, nu, &f);
  const double v_p = m.materials[0].p_wave_speed();
  // Symmetry sides: every node of a z plane moves alike (a plane P wave).
  for (Face face : {Face::XMin, Face::XMax, Face::YMin, Face::YMax}) {
    m.faces[int(face)] = BoundaryKind::Symmetry;
  }
  // 1e4 Pa: strains of 2.5e-5, so the nonlinear geometry changes speeds by less.
  m.excitations.push_back(
      {"push", 1e4, TimeFunction(Ricker{f, 1.5 / f}),
       PressureTarget{Face::ZMax, {{0, 0, kTop}, {2 * kCell, 2 * kCell, kTop}}}});
  const RunOutcome out = run_in_memory(m);
  ASSERT_EQ(out.records.probes.size(), 2u);

  const double v = measured_speed(out, 2, out.info.dt);
  std::printf(
      "P, nu %.2f: measured %.3f m/s, Eq. 14 %.3f m/s, relative %.2e (dt %.3e s, f %.2f "
      "Hz)\n",
      nu, v, v_p, v / v_p - 1, out.info.dt, f);
  EXPECT_NEAR(v / v_p, 1.0, kSpeedTolerance);

  // The set-up is clean: no lateral motion at either probe (symmetric bar
  // forces cancel, so what is left is round-off).
  for (const ProbeRecord& p : out.records.probes) {
    const double uz = max_abs(component(p, 2));
    std::printf("P: %s max |u_x|, |u_y| / max |u_z| = %.2e, %.2e\n", p.name.c_str(),
                max_abs(component(p, 0)) / uz, max_abs(component(p, 1)) / uz);
    EXPECT_GT(uz, 0);
    EXPECT_LE(max_abs(component(p, 0)), 1e-12 * uz) << p.name;
    EXPECT_LE(max_abs(component(p, 1)), 1e-12 * uz) << p.name;
  }
}

void s_wave(double nu) {
  // A plane S wave along z polarised in x: u_x(z, t), u_y = u_z = 0. No face
  // kind gives it (a symmetry face holds u_x on the x faces; a free x face
  // feels the sigma_zx traction and bends). In an infinite lattice the
  // laterally uniform motion has u_y = u_z = 0 by symmetry, so holding u_y and
  // u_z of every node stands in for the missing lateral extent; with free
  // sides the half masses of the face nodes then meet exactly their half sets
  // of bars, and the motion stays uniform across the section (checked below).
  double f = 0;
  Model m = column(true, nu, &f);
  const double v_s = m.materials[0].s_wave_speed();
  m.constraints.push_back({true, {}, {false, true, true}});
  // Linearised: Eq. 15 is a small-strain statement, and with nonlinear bars
  // the shear rotates the diagonals, whose second-order forces (relative size
  // ~ the strain, 6e-5 here) differ between face and interior nodes, so the
  // section would stay uniform only to that level rather than to round-off.
  m.geometry = Geometry::Linearised;
  m.outputs.probes.push_back({"side", {0, kCell, kShallow}});  // on the free x_min face
  // A uniform shear traction of 1e4 Pa on the top face, lumped like a
  // pressure: each top corner node gets the traction times its tributary area.
  for (std::uint32_t j = 0; j <= 2; ++j) {
    for (std::uint32_t i = 0; i <= 2; ++i) {
      const double area = kCell * kCell * (i == 1 ? 1.0 : 0.5) * (j == 1 ? 1.0 : 0.5);
      m.excitations.push_back({"shear", 1e4 * area, TimeFunction(Ricker{f, 1.5 / f}),
                               PointForceTarget{{i * kCell, j * kCell, kTop}, Axis::X}});
    }
  }
  const RunOutcome out = run_in_memory(m);
  ASSERT_EQ(out.records.probes.size(), 3u);

  const double v = measured_speed(out, 0, out.info.dt);
  std::printf(
      "S, nu %.2f: measured %.3f m/s, Eq. 15 %.3f m/s, relative %.2e (dt %.3e s, f %.2f "
      "Hz)\n",
      nu, v, v_s, v / v_s - 1, out.info.dt, f);
  EXPECT_NEAR(v / v_s, 1.0, kSpeedTolerance);

  // Plane motion: the face node moves with the axis node to round-off.
  const std::vector<double> axis = component(out.records.probes[0], 0);
  const std::vector<double> side = component(out.records.probes[2], 0);
  double worst = 0;
  for (std::size_t n = 0; n < axis.size(); ++n) {
    worst = std::max(worst, std::abs(axis[n] - side[n]));
  }
  std::printf("S: max |u_x(face) - u_x(axis)| / max |u_x| = %.2e\n", worst / max_abs(axis));
  EXPECT_GT(max_abs(axis), 0);
  // With the dilatation term a face node's theta is one-sided: its four
  // diagonals all point into the body, so they add the second difference of
  // u_x(z) instead of cancelling it as the eight of an interior node do; the
  // section stays uniform only to O((k h)^2) (measured 3e-4 and 7e-4 of the
  // amplitude at nu = 0.3 and 0.45). Bars alone keep it to round-off.
  const double uniformity = nu == 0.25 ? 1e-12 : 2e-3;
  EXPECT_LE(worst, uniformity * max_abs(axis));
  for (const ProbeRecord& p : out.records.probes) {
    EXPECT_EQ(max_abs(component(p, 1)), 0.0) << p.name;
    EXPECT_EQ(max_abs(component(p, 2)), 0.0) << p.name;
  }
}

// nu = 0.25 is the paper's lattice; 0.3 and 0.45 the dilatation lattice
// (docs/poisson.md), whose [100] speeds are the continuum's as well.
TEST(PlaneWaves, PWaveSpeedInALaterallyConstrainedColumnMatchesEq14WithinOnePercent) {
  for (const double nu : {0.25, 0.3, 0.45}) p_wave(nu);
}

TEST(PlaneWaves, SWaveSpeedInAColumnHeldToShearMotionMatchesEq15WithinOnePercent) {
  for (const double nu : {0.25, 0.3, 0.45}) s_wave(nu);
}

}  // namespace
}  // namespace ldem
