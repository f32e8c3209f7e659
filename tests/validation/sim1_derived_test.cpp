// SPDX-License-Identifier: Apache-2.0
// Simulation 1's derived products as the result file stores them (issue 8):
// the f-k maximum on the Rayleigh line at 50 Hz within one bin, the travel
// times at A with their errors, and v_P along the arc. Paper-sized: label
// `validation`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/derived_reader.hpp"
#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "run/run.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

constexpr double kSourceFrequency = 50;  // Hz, Eq. 18
constexpr double kTolerance = 0.02;      // SPEC 6: travel times within 2 % of theory

/// Runs an example into a temporary result file and reads its /derived back.
DerivedProducts run_and_read(const char* example) {
  auto scenario = load_scenario(std::string(LDEM_SOURCE_DIR) + "/examples/" + example);
  EXPECT_TRUE(scenario.ok()) << scenario.status().to_string();
  auto model = validate(scenario.value());
  EXPECT_TRUE(model.ok()) << model.status().to_string();
  const fs::path dir =
      fs::temp_directory_path() / ("ldem_sim1_derived_" + std::to_string(getpid()));
  fs::create_directories(dir);
  RunObserver quiet;
  RunRequest request;
  request.model = &model.value();
  request.output = dir / "sim1.h5";
  auto outcome = run(request, quiet);
  EXPECT_TRUE(outcome.ok()) << outcome.status().to_string();
  auto derived = read_derived(request.output);
  EXPECT_TRUE(derived.ok()) << derived.status().to_string();
  fs::remove_all(dir);
  return derived.ok() ? std::move(derived).value() : DerivedProducts{};
}

const ProbeArrivals& probe(const ArrivalSummary& a, const std::string& name) {
  for (const ProbeArrivals& p : a.probes) {
    if (p.probe == name) {
      return p;
    }
  }
  throw std::runtime_error("no probe " + name);
}

TEST(Simulation1Derived, FkMaximumLiesOnTheRayleighLineAt50HzAndTravelTimesMatchTheory) {
  const DerivedProducts d = run_and_read("sim1.textproto");
  ASSERT_EQ(d.fk_maps.size(), 1u);
  const FkMap& fk = d.fk_maps[0];
  const FkPeak& peak = fk.peak;
  const double k_rayleigh = peak.frequency / fk.theory.rayleigh_speed;
  std::printf(
      "f-k map of %s: %zu samples x %zu points, df %.4g Hz, dk %.4g 1/m; maximum %.4g m at f = "
      "%.4g Hz, k = %.4g 1/m (Rayleigh line there: k = %.4g 1/m); P line maximum at (%.4g Hz, "
      "%.4g 1/m), S line at (%.4g Hz, %.4g 1/m)\n",
      fk.line.c_str(), fk.samples, fk.points, fk.frequency_step, fk.wavenumber_step, peak.amplitude,
      peak.frequency, peak.wavenumber, k_rayleigh, fk.line_peaks[0].frequency,
      fk.line_peaks[0].wavenumber, fk.line_peaks[1].frequency, fk.line_peaks[1].wavenumber);
  EXPECT_LE(std::abs(peak.frequency - kSourceFrequency), fk.frequency_step);
  EXPECT_LE(std::abs(peak.wavenumber - k_rayleigh), fk.wavenumber_step);
  EXPECT_LE(std::abs(peak.wavenumber - kSourceFrequency / fk.theory.rayleigh_speed),
            fk.wavenumber_step);
  // The global maximum is the Rayleigh line's.
  EXPECT_EQ(fk.line_peaks[2].amplitude, peak.amplitude);

  ASSERT_TRUE(d.arrivals.has_value());
  const ProbeArrivals& a = probe(*d.arrivals, "A");
  ASSERT_TRUE(a.first_motion_error && a.group_arrival_error);
  std::printf("A (%.2f m): P %.5f s (theory %.5f, %+.2f %%), R %.5f s (theory %.5f, %+.2f %%)\n",
              a.distance, *a.first_motion, a.theory_p, 100 * *a.first_motion_error,
              *a.group_arrival, a.theory_r, 100 * *a.group_arrival_error);
  EXPECT_EQ(d.arrivals->first_motion_phase, "P");
  EXPECT_LE(std::abs(*a.first_motion_error), kTolerance);
  EXPECT_LE(std::abs(*a.group_arrival_error), kTolerance);

  ASSERT_TRUE(d.direction.has_value());
  EXPECT_EQ(d.direction->samples.size(), 10u);
  std::printf("v_P along the arc: mean %.2f m/s (theory %.2f), largest deviation %.2f %%\n",
              d.direction->mean_speed, d.direction->theory_speed,
              100 * d.direction->largest_deviation);
  EXPECT_LE(d.direction->largest_deviation, 0.02);
  EXPECT_NEAR(d.direction->mean_speed / d.direction->theory_speed, 1.0, kTolerance);

  ASSERT_EQ(d.excitations.size(), 1u);
  EXPECT_EQ(d.excitations[0].units, "m");
}

TEST(Simulation1Derived, SWaveOnlyVariantReportsTheSTravelTime) {
  const DerivedProducts d = run_and_read("sim1_swave.textproto");
  ASSERT_TRUE(d.arrivals.has_value());
  EXPECT_EQ(d.arrivals->first_motion_phase, "S");
  const ProbeArrivals& a = probe(*d.arrivals, "A");
  ASSERT_TRUE(a.first_motion_error.has_value());
  std::printf("S-wave-only variant at A: S %.5f s (theory %.5f, %+.2f %%)\n", *a.first_motion,
              a.theory_s, 100 * *a.first_motion_error);
  EXPECT_LE(std::abs(*a.first_motion_error), kTolerance);
  // No direction analysis: the first motion is not the P wave.
  EXPECT_FALSE(d.direction.has_value());
}

}  // namespace
}  // namespace ldem
