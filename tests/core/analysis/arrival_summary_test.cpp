// SPDX-License-Identifier: Apache-2.0
#include "analysis/arrival_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/model_builder.hpp"

namespace ldem {
namespace {

/// Simulation 1's ground and source (Eq. 18, 50 Hz, t_a = 0.02 s, t_b = 0.12 s)
/// at O = (0.25, 0, 23.75) in a box whose surface is z = 24 m.
Model sim1_like() {
  Model m = testing::box_model(240, 5, 48);
  m.domain.origin = {0, -1.25, 0};
  m.end_time = 0.5;
  ExcitationModel e;
  e.name = "source_O";
  e.amplitude = 0.002;
  e.time_function = TimeFunction(SineBurst{50, 0.02, 0.12});
  e.target = PrescribedDisplacementTarget{{0.25, 0, 23.75}, Axis::Z, 0.12};
  m.excitations.push_back(e);
  return m;
}

struct History {
  std::vector<double> time;
  std::vector<std::array<double, 3>> displacement;
};

/// The source's own function delayed by `delay` along z, sampled every dt.
History delayed_copy(const Model& m, double delay, double dt) {
  History h;
  for (double t = 0; t <= m.end_time; t += dt) {
    h.time.push_back(t);
    h.displacement.push_back({0, 0, 1e-4 * m.excitations[0].time_function(t - delay)});
  }
  return h;
}

TEST(ArrivalSummary, DelayedCopyOfTheSourceGivesItsKnownOnsetWithinOneSample) {
  const Model m = sim1_like();
  const double dt = 6.37e-4, delay = 0.05123;
  const History h = delayed_copy(m, delay, dt);
  const ProbeHistoryView view{"A", {24.75, 0, 23.75}, h.time, h.displacement};
  auto summary = summarise_arrivals(m, std::span(&view, 1));
  ASSERT_TRUE(summary.ok()) << summary.status().to_string();
  const ProbeArrivals& a = summary->probes.at(0);
  ASSERT_TRUE(a.first_motion && a.group_arrival);
  EXPECT_LT(std::abs(*a.first_motion - delay), dt);
  EXPECT_LT(std::abs(*a.group_arrival - delay), dt);
  EXPECT_EQ(summary->first_motion_phase, "P");
  EXPECT_DOUBLE_EQ(a.distance, 24.5);
  EXPECT_NEAR(a.phi_degrees, 0.0, 1e-12);
  EXPECT_NEAR(a.theory_p, 24.5 / 475.70, 1e-5);
  EXPECT_NEAR(*a.first_motion_error, *a.first_motion / a.theory_p - 1, 1e-15);
  EXPECT_NEAR(*a.group_arrival_error, *a.group_arrival / a.theory_r - 1, 1e-15);
}

TEST(ArrivalSummary, FirstMotionIsTheSWaveWhenXIsHeldEverywhere) {
  Model m = sim1_like();
  ConstraintModel hold_x;
  hold_x.all_nodes = true;
  hold_x.fixed = {true, false, false};
  m.constraints.push_back(hold_x);
  const History h = delayed_copy(m, 0.089, 6.37e-4);
  const ProbeHistoryView view{"A", {24.75, 0, 23.75}, h.time, h.displacement};
  auto summary = summarise_arrivals(m, std::span(&view, 1));
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->first_motion_phase, "S");
  const ProbeArrivals& a = summary->probes[0];
  EXPECT_NEAR(*a.first_motion_error, *a.first_motion / a.theory_s - 1, 1e-15);
}

TEST(ArrivalSummary, AngleBelowTheSurfaceIsMeasuredFromTheSource) {
  const Model m = sim1_like();
  const History h = delayed_copy(m, 0.05, 1e-3);
  const ProbeHistoryView view{"arc_45", {0.25 + 10, 0, 23.75 - 10}, h.time, h.displacement};
  auto summary = summarise_arrivals(m, std::span(&view, 1));
  ASSERT_TRUE(summary.ok());
  EXPECT_NEAR(summary->probes[0].phi_degrees, 45.0, 1e-12);
  EXPECT_NEAR(summary->probes[0].distance, 10 * std::sqrt(2.0), 1e-12);
  // 10 m down there is no Rayleigh wave to compare the group arrival with.
  EXPECT_TRUE(summary->probes[0].group_arrival.has_value());
  EXPECT_FALSE(summary->probes[0].group_arrival_error.has_value());
}

TEST(ArrivalSummary, StagedSourceIsPickedWithinItsStageOnly) {
  // The source runs in a stage from 0.1 to 0.3 s; a louder burst at 0.35 s (a
  // later stage's load) must not move the picks.
  Model m = sim1_like();
  m.excitations[0].active_from = 0.1;
  m.excitations[0].active_until = 0.3;
  const double dt = 5e-4, delay = 0.05;
  History h;
  for (double t = 0; t <= m.end_time; t += dt) {
    const double own = m.excitations[0].time_function(t - 0.1 - delay);
    const double later = 10 * TimeFunction(SineBurst{50, 0, 0.1})(t - 0.35);
    h.time.push_back(t);
    h.displacement.push_back({0, 0, 1e-4 * (own + later)});
  }
  const ProbeHistoryView view{"A", {24.75, 0, 23.75}, h.time, h.displacement};
  auto summary = summarise_arrivals(m, std::span(&view, 1));
  ASSERT_TRUE(summary.ok()) << summary.status().to_string();
  const ProbeArrivals& a = summary->probes[0];
  ASSERT_TRUE(a.first_motion && a.group_arrival);
  EXPECT_LT(std::abs(*a.first_motion - delay), dt);
  EXPECT_LT(std::abs(*a.group_arrival - delay), dt);
}

TEST(ArrivalSummary, PressurePatchSourceIsThePatchCentreOnItsFace) {
  Model m = sim1_like();
  PressureTarget patch;
  patch.face = Face::ZMax;
  patch.rectangle = {{0, -5, 0}, {1.25, 5, 0}};  // wider than the body in y
  m.excitations[0].target = patch;
  const Vec3 o = excitation_point(m, m.excitations[0]);
  EXPECT_DOUBLE_EQ(o.x, 0.625);
  EXPECT_DOUBLE_EQ(o.y, 0.0);
  EXPECT_DOUBLE_EQ(o.z, 24.0);
}

TEST(ArrivalSummary, NoExcitationOrASilentOneIsAFailedPrecondition) {
  Model m = sim1_like();
  const History h = delayed_copy(m, 0.05, 1e-3);
  const ProbeHistoryView view{"A", {24.75, 0, 23.75}, h.time, h.displacement};
  m.excitations[0].time_function = TimeFunction(SineBurst{50, 0.6, 0.7});  // after the run
  auto silent = summarise_arrivals(m, std::span(&view, 1));
  ASSERT_FALSE(silent.ok());
  EXPECT_EQ(silent.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(silent.status().message().find("source_O"), std::string::npos);
  m.excitations.clear();
  auto none = summarise_arrivals(m, std::span(&view, 1));
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), StatusCode::kFailedPrecondition);
}

TEST(ArrivalSummary, HistoryWithMismatchedLengthsIsRejectedByName) {
  const Model m = sim1_like();
  History h = delayed_copy(m, 0.05, 1e-3);
  h.displacement.pop_back();
  const ProbeHistoryView view{"B", {24.75, 0, 23.75}, h.time, h.displacement};
  auto r = summarise_arrivals(m, std::span(&view, 1));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(r.status().message().find("probe B"), std::string::npos);
}

}  // namespace
}  // namespace ldem
