// SPDX-License-Identifier: Apache-2.0
#include "analysis/arrival_picking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ldem {
namespace {

TEST(ArrivalPicking, FirstMotionOfASyntheticOnsetIsWithinOneSample) {
  // A wavelet starting with a kink at t0 (linear rise): a small fraction
  // crosses within one sample of the true onset.
  const double dt = 1e-3, t0 = 0.1234;
  std::vector<double> t, x;
  for (int i = 0; i < 1000; ++i) {
    t.push_back(i * dt);
    const double tau = t.back() - t0;
    x.push_back(tau > 0 ? std::sin(2 * std::numbers::pi * 20 * tau) * std::exp(-tau / 0.1) : 0.0);
  }
  const auto pick = first_motion_time(t, x, 0.02);
  ASSERT_TRUE(pick.has_value());
  EXPECT_LT(std::abs(*pick - t0), dt);
}

TEST(ArrivalPicking, EnvelopeOfAModulatedCarrierIsItsModulation) {
  const double dt = 1e-4;
  std::vector<double> x, expected;
  for (int i = 0; i < 4000; ++i) {
    const double t = i * dt, a = std::exp(-std::pow((t - 0.2) / 0.05, 2));
    x.push_back(a * std::cos(2 * std::numbers::pi * 100 * t));
    expected.push_back(a);
  }
  const std::vector<double> e = envelope(x);
  for (std::size_t i = 500; i < 3500; ++i) EXPECT_NEAR(e[i], expected[i], 2e-3);
}

TEST(ArrivalPicking, SourcePickOfADelayedCopyCancelsTheDelay) {
  // A receiver that sees the source delayed by T: pick(receiver) - pick(source) = T.
  const TimeFunction burst(SineBurst{50, 0.02, 0.12});
  const double delay = 0.0517, dt = 2e-5;
  std::vector<double> t, x;
  for (int i = 0; i < 20000; ++i) {
    t.push_back(i * dt);
    x.push_back(-3.0 * burst(t.back() - delay));
  }
  for (PickRule rule : {PickRule::FirstMotion, PickRule::GroupArrival}) {
    const double receiver = rule == PickRule::FirstMotion ? *first_motion_time(t, x, 0.02)
                                                          : *group_arrival_time(t, x, 0.1);
    EXPECT_NEAR(
        receiver - *source_pick_time(burst, 0.4, rule, rule == PickRule::FirstMotion ? 0.02 : 0.1),
        delay, 2 * dt);
  }
}

TEST(ArrivalPicking, ZeroTraceHasNoPick) {
  const std::vector<double> t{0, 1, 2}, x{0, 0, 0};
  EXPECT_FALSE(first_motion_time(t, x, 0.02).has_value());
  EXPECT_FALSE(group_arrival_time(t, x, 0.1).has_value());
}

// A run of zero or one step records one sample or none: no transform, no crash.
TEST(Envelope, OfASeriesTooShortToTransformIsItsMagnitude) {
  EXPECT_TRUE(envelope(std::vector<double>{}).empty());
  EXPECT_EQ(envelope(std::vector<double>{-2.5}), std::vector<double>{2.5});
  const std::vector<double> t{0.0}, x{0.0};
  EXPECT_FALSE(group_arrival_time(t, x, 0.1).has_value());
}

}  // namespace
}  // namespace ldem
