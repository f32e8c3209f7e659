// SPDX-License-Identifier: Apache-2.0
// run()'s stability invariant: a step above the stability limit ends the run
// FAILED with NUMERICAL_INSTABILITY and when, within the check interval of the
// blow-up, whatever the energy sampling (here one sample, at the end); a
// stable run of the same model completes.
#include "run/run.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "solver/simulation.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

Model pushed_block() {
  Model m = testing::box_model(6, 4, 5);
  m.faces[int(Face::ZMin)] = BoundaryKind::Fixed;
  m.excitations.push_back(
      {"push", 1e5, TimeFunction(Ricker{60, 0.02}), PointForceTarget{{1.5, 1.0, 2.5}, Axis::Z}});
  m.end_time = 1.0;
  m.outputs.energy_interval = m.end_time;  // one energy sample, at the end
  return m;
}

// The time in "... at t = 0.0123 s" of an instability message.
double failure_time(const std::string& message) {
  const std::size_t at = message.find("at t = ");
  return at == std::string::npos ? -1 : std::strtod(message.c_str() + at + 7, nullptr);
}

TEST(Run, AStepAboveTheStabilityLimitFailsSoonWithTheReason) {
  const Model m = pushed_block();
  Prepared prepared = testing::prepared(m);
  prepared.time_step.dt = 1.05 * prepared.time_step.limit;
  prepared.time_step.steps = std::uint64_t(m.end_time / prepared.time_step.dt);
  RunObserver quiet;
  RunRequest request;
  request.model = &m;
  const Result<RunOutcome> out = run(request, std::move(prepared), quiet);
  ASSERT_FALSE(out.ok());
  EXPECT_EQ(out.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(out.status().reason(), "NUMERICAL_INSTABILITY");
  const std::string& message = out.status().message();
  EXPECT_EQ(message.rfind("unstable: ", 0), 0u) << message;
  // Where, and the likely cause: the step is 105 % of the limit.
  EXPECT_NE(message.find("the motion is largest at the "), std::string::npos) << message;
  EXPECT_NE(message.find(" node at ("), std::string::npos) << message;
  EXPECT_NE(message.find("in ground (v_P = 475.69"), std::string::npos) << message;
  EXPECT_NE(message.find("Likely causes: dt = "), std::string::npos) << message;
  EXPECT_NE(message.find(" is 105 % of the estimated stability limit"), std::string::npos)
      << message;
  // Long before the end (and the one energy sample): the invariant is the solver's.
  const double t = failure_time(out.status().message());
  EXPECT_GT(t, 0) << out.status().message();
  EXPECT_LT(t, 0.2 * m.end_time) << out.status().message();
}

TEST(Run, TheSameModelAtItsOwnStepCompletes) {
  Model m = pushed_block();
  m.end_time = 0.1;
  m.outputs.energy_interval = m.end_time;
  RunObserver quiet;
  RunRequest request;
  request.model = &m;
  const Result<RunOutcome> out = run(request, quiet);
  ASSERT_TRUE(out.ok()) << out.status().to_string();
  EXPECT_GT(out->info.steps, Simulation::kStabilityCheckInterval);
}

}  // namespace
}  // namespace ldem
