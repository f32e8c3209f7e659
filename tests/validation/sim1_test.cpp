// SPDX-License-Identifier: Apache-2.0
// Simulation 1 of the paper on its full lattice (SPEC 3, issue: walking
// skeleton): travel times at receiver A against distance / velocity, and the
// P speed along the r = 24 m arc. Paper-sized: ctest label `validation`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "analysis/arrival_picking.hpp"
#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "run/run.hpp"

namespace ldem {
namespace {

// The picking rules of docs/arrival-picking.md.
constexpr double kFirstMotionFraction = 0.02;
constexpr double kGroupFraction = 0.1;
constexpr double kTolerance = 0.02;  // SPEC 6: travel times within 2 % of theory

struct Sim1Run {
  Model model;
  RunOutcome outcome;
};

Sim1Run run_example(const char* file) {
  auto scenario = load_scenario(std::string(LDEM_SOURCE_DIR) + "/examples/" + file);
  if (!scenario.ok()) throw std::runtime_error(scenario.status().to_string());
  auto model = validate(scenario.value());
  if (!model.ok()) throw std::runtime_error(model.status().to_string());
  Sim1Run r{std::move(model).value(), {}};
  RunObserver quiet;
  RunRequest request;
  request.model = &r.model;
  auto outcome = run(request, quiet);
  if (!outcome.ok()) throw std::runtime_error(outcome.status().to_string());
  r.outcome = std::move(outcome).value();
  return r;
}

const ProbeRecord& probe(const RunOutcome& out, const std::string& name) {
  for (const ProbeRecord& p : out.records.probes) {
    if (p.name == name) return p;
  }
  throw std::runtime_error("no probe " + name);
}

std::vector<double> component(const ProbeRecord& p, int axis) {
  std::vector<double> x;
  for (const auto& u : p.displacement) x.push_back(u[axis]);
  return x;
}

std::vector<double> magnitude(const ProbeRecord& p) {
  std::vector<double> x;
  for (const auto& u : p.displacement) x.push_back(std::hypot(u[0], u[1], u[2]));
  return x;
}

// Distance from the driven node to a probe's node.
double distance_from_source(const Model& m, const ProbeRecord& p) {
  const auto& target = std::get<PrescribedDisplacementTarget>(m.excitations[0].target);
  // The source point is a node of the lattice (a cell centre), so point = node.
  const Vec3 s = target.point, q = p.node.position;
  return std::hypot(q.x - s.x, q.y - s.y, q.z - s.z);
}

double source_pick(const Model& m, PickRule rule, double fraction) {
  return *source_pick_time(m.excitations[0].time_function, 0.2, rule, fraction);
}

TEST(Simulation1, TravelTimesOfPAndRayleighAtAMatchTheory) {
  const Sim1Run r = run_example("sim1.textproto");
  const MaterialModel& g = r.model.materials[0];
  const ProbeRecord& a = probe(r.outcome, "A");
  const double d = distance_from_source(r.model, a);
  const double p_travel = *first_motion_time(a.time, magnitude(a), kFirstMotionFraction) -
                          source_pick(r.model, PickRule::FirstMotion, kFirstMotionFraction);
  const double r_travel = *group_arrival_time(a.time, component(a, 2), kGroupFraction) -
                          source_pick(r.model, PickRule::GroupArrival, kGroupFraction);
  const double p_theory = d / g.p_wave_speed(), r_theory = d / g.rayleigh_wave_speed();
  std::printf(
      "Simulation 1 at A (%.2f m): P %.5f s (theory %.5f, %+.2f %%), R %.5f s (theory %.5f, "
      "%+.2f %%); dt %.4g s, energy residual %.2e\n",
      d, p_travel, p_theory, 100 * (p_travel / p_theory - 1), r_travel, r_theory,
      100 * (r_travel / r_theory - 1), r.outcome.info.dt, r.outcome.info.max_relative_residual);
  EXPECT_NEAR(p_travel / p_theory, 1.0, kTolerance);
  EXPECT_NEAR(r_travel / r_theory, 1.0, kTolerance);
  EXPECT_LT(r.outcome.info.max_relative_residual, 1e-3);

  // The P speed on the r = 24 m arc, phi = 0..45 degrees (Fig. 6).
  std::vector<double> speeds;
  const double lag = source_pick(r.model, PickRule::FirstMotion, kFirstMotionFraction);
  for (int phi = 0; phi <= 45; phi += 5) {
    char name[16];
    std::snprintf(name, sizeof name, "arc_%02d", phi);
    const ProbeRecord& p = probe(r.outcome, name);
    speeds.push_back(distance_from_source(r.model, p) /
                     (*first_motion_time(p.time, magnitude(p), kFirstMotionFraction) - lag));
  }
  double mean = 0;
  for (double v : speeds) mean += v / double(speeds.size());
  double worst = 0;
  for (std::size_t i = 0; i < speeds.size(); ++i) {
    std::printf("  phi %2zu deg: v_P %.2f m/s (%.3f of the mean)\n", 5 * i, speeds[i],
                speeds[i] / mean);
    worst = std::max(worst, std::abs(speeds[i] / mean - 1));
  }
  std::printf("  mean %.2f m/s (theory %.2f), largest deviation from the mean %.2f %%\n", mean,
              g.p_wave_speed(), 100 * worst);
  EXPECT_LE(worst, 0.02);
  EXPECT_NEAR(mean / g.p_wave_speed(), 1.0, kTolerance);
}

TEST(Simulation1, TravelTimeOfSInTheSWaveOnlyVariantMatchesTheory) {
  const Sim1Run r = run_example("sim1_swave.textproto");
  const ProbeRecord& a = probe(r.outcome, "A");
  const double d = distance_from_source(r.model, a);
  const double s_travel = *first_motion_time(a.time, magnitude(a), kFirstMotionFraction) -
                          source_pick(r.model, PickRule::FirstMotion, kFirstMotionFraction);
  const double s_theory = d / r.model.materials[0].s_wave_speed();
  std::printf("S-wave-only variant at A: S %.5f s (theory %.5f, %+.2f %%)\n", s_travel, s_theory,
              100 * (s_travel / s_theory - 1));
  EXPECT_NEAR(s_travel / s_theory, 1.0, kTolerance);
  // With x held everywhere nothing moves along x.
  for (const auto& u : a.displacement) ASSERT_EQ(u[0], 0.0);
}

}  // namespace
}  // namespace ldem
