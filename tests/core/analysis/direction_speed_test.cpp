// SPDX-License-Identifier: Apache-2.0
#include "analysis/direction_speed.hpp"

#include <gtest/gtest.h>

namespace ldem {
namespace {

ArrivalSummary arcs(std::vector<std::pair<std::string, double>> travel_times) {
  ArrivalSummary a;
  a.p_wave_speed = 475.70;
  double phi = 0;
  for (const auto& [name, t] : travel_times) {
    ProbeArrivals p;
    p.probe = name;
    p.distance = 24;
    p.phi_degrees = phi;
    phi += 5;
    p.first_motion = t;
    a.probes.push_back(p);
  }
  return a;
}

TEST(DirectionSpeed, SpeedsAreDistanceOverTravelTimeNormalisedByTheirMean) {
  // 24 m in 0.05 s and 0.0625 s: 480 and 384 m/s, mean 432 m/s. "A" is not on the arc.
  const ArrivalSummary a = arcs({{"arc_00", 0.05}, {"A", 0.01}, {"arc_05", 0.0625}});
  auto d = direction_speed(a);
  ASSERT_TRUE(d.ok()) << d.status().to_string();
  ASSERT_EQ(d->samples.size(), 2u);
  EXPECT_EQ(d->samples[1].probe, "arc_05");
  EXPECT_DOUBLE_EQ(d->samples[0].speed, 480.0);
  EXPECT_DOUBLE_EQ(d->samples[1].speed, 384.0);
  EXPECT_DOUBLE_EQ(d->mean_speed, 432.0);
  EXPECT_DOUBLE_EQ(d->samples[0].normalised, 480.0 / 432.0);
  EXPECT_DOUBLE_EQ(d->largest_deviation, 48.0 / 432.0);
  EXPECT_DOUBLE_EQ(d->samples[1].phi_degrees, 10.0);
  EXPECT_DOUBLE_EQ(d->theory_speed, 475.70);
}

TEST(DirectionSpeed, FewerThanTwoArcProbesOrAnSWaveRunIsAFailedPrecondition) {
  auto one = direction_speed(arcs({{"arc_00", 0.05}, {"A", 0.05}}));
  ASSERT_FALSE(one.ok());
  EXPECT_EQ(one.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(one.status().message().find("arc*"), std::string::npos);
  ArrivalSummary s = arcs({{"arc_00", 0.05}, {"arc_05", 0.05}});
  s.first_motion_phase = std::string(1, 'S');
  auto swave = direction_speed(s);
  ASSERT_FALSE(swave.ok());
  EXPECT_EQ(swave.status().code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace ldem
