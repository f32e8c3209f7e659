// SPDX-License-Identifier: Apache-2.0
// prepare(): the split from validate() (which builds no lattice and leaves the
// time step to prepare), the time step rule, the lattice's own checks and
// warnings, and the Simulation that takes what it gives.
#include "solver/prepare.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "solver/simulation.hpp"
#include "solver/stable_step.hpp"
#include "support/scenario_files.hpp"

namespace ldem {
namespace {

Model validated(const v1::Scenario& s) {
  Result<Model> m = validate(s);
  EXPECT_TRUE(m.ok()) << m.status().to_string();
  return m.ok() ? std::move(m).value() : Model{};
}

TEST(Prepare, ValidateLeavesTheTimeStepAndTheStabilityCheckToIt) {
  v1::Scenario s = small_valid();
  s.mutable_time()->set_fixed_dt(1e-3);  // above this lattice's limit (about 6e-5 s)
  const Model m = validated(s);
  EXPECT_EQ(m.report.dt, 0);
  EXPECT_EQ(m.report.steps, 0u);
  const Result<Prepared> p = prepare(m);
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
  ASSERT_EQ(p.status().violations().size(), 1u) << p.status().to_string();
  EXPECT_EQ(p.status().violations()[0].field, "time.fixed_dt");
  EXPECT_NE(p.status().violations()[0].reason.find("1.000e-03"), std::string::npos);
}

TEST(Prepare, TheStepIsTheSafetyFactorTimesTheLanczosLimitOfTheAssembledLattice) {
  const Model m = validated(small_valid());
  const Result<Prepared> p = prepare(m);
  ASSERT_TRUE(p.ok()) << p.status().to_string();
  // The limit is the estimate's on the lattice assemble() builds, independently here.
  const double limit = estimate_stability(assemble(m)).dt_limit;
  EXPECT_EQ(p->time_step.limit, limit);
  EXPECT_EQ(p->time_step.dt, 0.9 * limit);
  // 0.05 s in steps of dt, the last one reaching end_time.
  EXPECT_GE(double(p->time_step.steps) * p->time_step.dt, 0.05 - 1e-9 * p->time_step.dt);
  EXPECT_LT(double(p->time_step.steps - 1) * p->time_step.dt, 0.05);
}

TEST(Prepare, AFixedStepIsTakenAsGivenAndCountsExactly) {
  Model m = validated(small_valid());
  m.fixed_dt = 1e-5;
  const TimeStep t = time_step_for(m, 6e-5);
  EXPECT_EQ(t.dt, 1e-5);
  EXPECT_EQ(t.limit, 6e-5);
  EXPECT_EQ(t.steps, 5000u);  // 0.05 / 1e-5, not 5001 from rounding
}

TEST(Prepare, ReportsALatticeProblemAtTheExcitationsFieldPath) {
  v1::Scenario s = small_valid();
  // (0, 0, 1) is a corner on the x_min symmetry face: its x is held.
  v1::Excitation* e = s.add_excitations();
  *e = s.excitations(0);
  e->set_name("held");
  e->mutable_prescribed_displacement()->mutable_point()->set_x(0);
  e->mutable_prescribed_displacement()->mutable_point()->set_y(0);
  e->mutable_prescribed_displacement()->mutable_point()->set_z(1);
  e->mutable_prescribed_displacement()->set_axis(v1::AXIS_X);
  const Result<Prepared> p = prepare(validated(s));
  ASSERT_FALSE(p.ok());
  ASSERT_EQ(p.status().violations().size(), 1u) << p.status().to_string();
  const FieldViolation& v = p.status().violations()[0];
  EXPECT_EQ(v.field, "excitations[1].prescribed_displacement.point");
  EXPECT_NE(v.reason.find("boundaries.x_min (symmetry)"), std::string::npos) << v.reason;
}

TEST(Prepare, TheReportGetsTheTimeStepAndTheLatticesWarningsAfterTheOthers) {
  v1::Scenario s = small_valid();
  v1::Excitation* e = s.add_excitations();
  e->set_name("idle");
  e->set_amplitude(10);
  *e->mutable_time_function() = s.excitations(0).time_function();
  e->mutable_point_force()->mutable_point()->set_z(1);  // (0, 0, 1), held in x
  e->mutable_point_force()->set_axis(v1::AXIS_X);
  s.mutable_materials(0)->set_poisson_ratio(0.3);  // with bars only, a warning validate() gives
  s.mutable_materials(0)->set_poisson_model(v1::POISSON_MODEL_BARS_ONLY);
  s.mutable_boundaries()->set_x_max(v1::BOUNDARY_KIND_FIXED);  // no layer to warn of
  s.mutable_boundaries()->set_z_min(v1::BOUNDARY_KIND_FIXED);
  const Model m = validated(s);
  ASSERT_EQ(m.report.warnings.size(), 1u);
  const Result<Prepared> p = prepare(m);
  ASSERT_TRUE(p.ok()) << p.status().to_string();
  ASSERT_EQ(p->warnings.size(), 1u);
  EXPECT_NE(p->warnings[0].find("excitations[1]: the point force acts along x"), std::string::npos)
      << p->warnings[0];

  const ModelReport r = prepared_report(m, p.value());
  EXPECT_EQ(r.dt, p->time_step.dt);
  EXPECT_EQ(r.dt_limit, p->time_step.limit);
  EXPECT_EQ(r.steps, p->time_step.steps);
  EXPECT_EQ(r.nodes, m.report.nodes);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0], m.report.warnings[0]);
  EXPECT_EQ(r.warnings[1], p->warnings[0]);
}

TEST(Prepare, TheSimulationTakesTheLatticeAndTheStep) {
  const Model m = validated(small_valid());
  Result<Prepared> p = prepare(m);
  ASSERT_TRUE(p.ok()) << p.status().to_string();
  const TimeStep t = p->time_step;
  const double mass = p->lattice.total_mass();
  auto sim = Simulation::create(m, std::move(p).value(), {});
  ASSERT_TRUE(sim.ok()) << sim.status().to_string();
  EXPECT_EQ(sim.value()->dt(), t.dt);
  EXPECT_EQ(sim.value()->time_step().steps, t.steps);
  EXPECT_EQ(sim.value()->lattice().total_mass(), mass);

  Prepared unprepared;  // no time step
  unprepared.lattice = assemble(m);
  const auto refused = Simulation::create(m, std::move(unprepared), {});
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace ldem
