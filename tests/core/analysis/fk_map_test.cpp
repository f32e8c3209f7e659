// SPDX-License-Identifier: Apache-2.0
#include "analysis/fk_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ldem {
namespace {

constexpr double kPi = std::numbers::pi;
const FkTheory kSand{475.70, 274.64, 252.51};

struct Field {
  std::vector<double> time, s, uz;
};

/// u_z(t, s) on n samples dt apart and the given arc lengths.
template <typename F>
Field sample(std::size_t n, double dt, std::vector<double> s, F u) {
  Field f;
  f.s = std::move(s);
  for (std::size_t i = 0; i < n; ++i) {
    f.time.push_back(double(i) * dt);
    for (double x : f.s) {
      f.uz.push_back(u(f.time.back(), x));
    }
  }
  return f;
}

std::vector<double> even(std::size_t points, double ds) {
  std::vector<double> s;
  for (std::size_t p = 0; p < points; ++p) {
    s.push_back(double(p) * ds);
  }
  return s;
}

TEST(FkMap, PlaneWaveReadsItsAmplitudeAtItsFrequencyAndWavenumber) {
  // 400 samples of 1 ms (df = 2.5 Hz), 100 points 0.5 m apart (dk = 0.02 /m):
  // f0 = 50 Hz and k0 = 0.2 /m are bins 20 and 10.
  const double amplitude = 3e-3, f0 = 50, k0 = 0.2;
  const Field f = sample(400, 1e-3, even(100, 0.5), [&](double t, double x) {
    return amplitude * std::cos(2 * kPi * (f0 * t - k0 * x));
  });
  auto map = fk_map("surface", f.time, f.s, f.uz, kSand);
  ASSERT_TRUE(map.ok()) << map.status().to_string();
  EXPECT_NEAR(map->frequency_step, 2.5, 1e-9);
  EXPECT_NEAR(map->wavenumber_step, 0.02, 1e-9);
  EXPECT_EQ(map->frequency.size(), 201u);
  EXPECT_EQ(map->wavenumber.size(), 100u);
  EXPECT_NEAR(map->peak.frequency, f0, 1e-9);
  EXPECT_NEAR(map->peak.wavenumber, k0, 1e-9);
  EXPECT_NEAR(map->peak.amplitude, amplitude, 1e-9);
  // Everywhere else the map is (numerically) empty.
  double elsewhere = 0;
  for (std::size_t m = 0; m < map->frequency.size(); ++m) {
    for (std::size_t r = 0; r < map->wavenumber.size(); ++r) {
      if (m != 20 || std::abs(map->wavenumber[r] - k0) > 1e-9) {
        elsewhere = std::max(elsewhere, map->amplitude[m * map->wavenumber.size() + r]);
      }
    }
  }
  EXPECT_LT(elsewhere, 1e-12);
}

TEST(FkMap, WaveTowardsTheFirstPointHasNegativeWavenumber) {
  const Field f = sample(400, 1e-3, even(100, 0.5),
                         [](double t, double x) { return std::cos(2 * kPi * (50 * t + 0.2 * x)); });
  auto map = fk_map("surface", f.time, f.s, f.uz, kSand);
  ASSERT_TRUE(map.ok());
  EXPECT_NEAR(map->peak.wavenumber, -0.2, 1e-9);
}

TEST(FkMap, UnevenlySpacedPointsAreResampledAndTheirPeakStaysWithinOneBin) {
  // 200 points requested over 100 m find nodes 0.5 m apart with one gap of
  // 1 m, as Simulation 1's surface line does; two points share a node.
  std::vector<double> s;
  for (int p = 0; p < 201; ++p) {
    if (p != 97) {
      s.push_back(0.5 * p);
    }
  }
  s.insert(s.begin() + 50, s[50]);
  const double f0 = 50, v = 252.51;
  const Field f = sample(786, 6.37e-4, s,
                         [&](double t, double x) { return std::sin(2 * kPi * f0 * (t - x / v)); });
  auto map = fk_map("surface", f.time, f.s, f.uz, kSand);
  ASSERT_TRUE(map.ok()) << map.status().to_string();
  EXPECT_EQ(map->points, 200u);
  EXPECT_NEAR(map->spacing, 0.5025125628, 1e-9);
  EXPECT_LE(std::abs(map->peak.frequency - f0), map->frequency_step);
  EXPECT_LE(std::abs(map->peak.wavenumber - f0 / v), map->wavenumber_step);
  // The Rayleigh line's maximum is that peak.
  EXPECT_EQ(map->line_peaks[2].frequency, map->peak.frequency);
  EXPECT_EQ(map->line_peaks[2].wavenumber, map->peak.wavenumber);
}

TEST(FkMap, EachTheoryLineFindsTheWaveTravellingAtItsSpeed) {
  // A strong Rayleigh-speed wave at 50 Hz and a weaker P-speed wave at 40 Hz:
  // the P line's maximum is the weaker wave, not the global peak.
  const Field f = sample(1000, 5e-4, even(256, 0.5), [](double t, double x) {
    return 2 * std::cos(2 * kPi * 50 * (t - x / 252.51)) +
           std::cos(2 * kPi * 40 * (t - x / 475.70));
  });
  auto map = fk_map("surface", f.time, f.s, f.uz, kSand);
  ASSERT_TRUE(map.ok());
  EXPECT_NEAR(map->peak.frequency, 50, 1e-9);
  EXPECT_NEAR(map->line_peaks[0].frequency, 40, 1e-9);
  EXPECT_LE(std::abs(map->line_peaks[0].wavenumber - 40 / 475.70), map->wavenumber_step);
  EXPECT_NEAR(map->line_peaks[2].frequency, 50, 1e-9);
}

TEST(FkMap, BadInputsAreRejectedWithTheLineAndTheReason) {
  const Field good = sample(8, 1e-3, even(6, 0.5), [](double, double) { return 1.0; });
  auto expect_invalid = [](const Result<FkMap>& r, const std::string& words) {
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(r.status().message().find("line L"), std::string::npos) << r.status().message();
    EXPECT_NE(r.status().message().find(words), std::string::npos) << r.status().message();
  };
  expect_invalid(
      fk_map("L", std::span(good.time).first(3), good.s, std::span(good.uz).first(18), kSand),
      "at least 4 samples");
  expect_invalid(fk_map("L", good.time, good.s, std::span(good.uz).first(10), kSand),
                 "u_z has 10 values");
  std::vector<double> backwards = good.s;
  std::swap(backwards[1], backwards[2]);
  expect_invalid(fk_map("L", good.time, backwards, good.uz, kSand), "in order along the line");
  std::vector<double> same(6, 0.0);
  expect_invalid(fk_map("L", good.time, same, good.uz, kSand), "4 distinct points");
  std::vector<double> repeated = good.time;
  repeated[3] = repeated[2];
  expect_invalid(fk_map("L", repeated, good.s, good.uz, kSand), "strictly increasing");
  expect_invalid(fk_map("L", good.time, good.s, good.uz, FkTheory{475.7, 0, 252.5}),
                 "speeds must be > 0");
}

TEST(FkMap, ArcLengthsAreDistancesAlongTheLine) {
  const std::vector<Vec3> positions{{1, 0, 2}, {1.5, 0.1, 2}, {3, -0.1, 2.2}};
  const std::vector<double> s = arc_lengths(positions, {1, 0, 2}, {5, 0, 2});
  EXPECT_DOUBLE_EQ(s[0], 0.0);
  EXPECT_DOUBLE_EQ(s[1], 0.5);
  EXPECT_DOUBLE_EQ(s[2], 2.0);
  EXPECT_EQ(arc_lengths(positions, {1, 0, 2}, {1, 0, 2}), std::vector<double>(3, 0.0));
}

}  // namespace
}  // namespace ldem
