// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>

#include "recorders/recorder.hpp"

namespace ldem {
namespace {

TEST(SampleClock, SamplesFollowTheIntervalNotTheTimeStep) {
  // Simulation 1's step against a 1 ms interval: the k-th sample lies within
  // one step after k ms, and there is one sample per interval.
  const double dt = 6.37e-4, interval = 1e-3;
  SampleClock clock(interval);
  std::vector<double> sampled;
  double t_last = 0;
  for (int n = 0; n * dt <= 0.5; ++n) {
    const double t = n * dt;
    t_last = t;
    if (clock.due(t)) {
      clock.mark(t);
      sampled.push_back(t);
    }
  }
  ASSERT_EQ(sampled.size(), std::size_t(std::floor(t_last / interval)) + 1);  // 500
  for (std::size_t k = 0; k < sampled.size(); ++k) {
    EXPECT_GE(sampled[k], k * interval - 1e-12);
    EXPECT_LT(sampled[k], k * interval + dt);
  }
}

TEST(SampleClock, ZeroIntervalSamplesEveryStep) {
  SampleClock clock(0);
  for (int n = 0; n < 5; ++n) {
    EXPECT_TRUE(clock.due(n * 1e-3));
    clock.mark(n * 1e-3);
  }
}

}  // namespace
}  // namespace ldem
