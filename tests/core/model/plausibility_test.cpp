// SPDX-License-Identifier: Apache-2.0
// validate()'s plausibility warnings (model/plausibility.cpp): a unit slip in
// a material or a load, outputs no wave reaches or inside the absorbing
// layer, a layer that fills the domain; and none of them for the reference
// scenarios' grounds and loads, which are plausible.
#include <gtest/gtest.h>

#include <string>

#include "io/scenario_file.hpp"
#include "model/report.hpp"
#include "model/validate.hpp"
#include "solver/prepare.hpp"
#include "support/scenario_files.hpp"

namespace ldem {
namespace {

std::vector<std::string> warnings_of(const v1::Scenario& s) {
  const Result<Model> m = validate(s);
  EXPECT_TRUE(m.ok()) << m.status().to_string();
  return m.ok() ? m->report.warnings : std::vector<std::string>{};
}

// The warnings that contain every one of `parts`, joined for a failure message.
std::string matching(const std::vector<std::string>& warnings,
                     std::initializer_list<std::string> parts) {
  std::string found;
  for (const std::string& w : warnings) {
    bool all = true;
    for (const std::string& p : parts) all &= w.find(p) != std::string::npos;
    if (all) found += w + "\n";
  }
  return found;
}

std::string all_of(const std::vector<std::string>& warnings) {
  std::string text;
  for (const std::string& w : warnings) text += "  " + w + "\n";
  return text;
}

// small_valid with no absorbing faces and no snapshots (free to shorten
// end_time), so that only the check under test warns.
v1::Scenario free_small() {
  v1::Scenario s = small_valid();
  s.mutable_outputs()->clear_snapshot_times();
  s.mutable_boundaries()->set_x_max(v1::BOUNDARY_KIND_FIXED);
  s.mutable_boundaries()->set_z_min(v1::BOUNDARY_KIND_FIXED);
  return s;
}

TEST(Plausibility, ThePlausibleSmallScenarioHasNoneOfTheseWarnings) {
  const std::vector<std::string> w = warnings_of(free_small());
  EXPECT_EQ(matching(w, {"implausible"}), "");
  EXPECT_EQ(matching(w, {"strains"}), "");
  EXPECT_EQ(matching(w, {"no wave reaches"}), "");
}

TEST(Plausibility, AModulusInMegapascalsTypedAsPascalsIsCaughtWithTheConversion) {
  v1::Scenario s = free_small();
  s.mutable_materials(0)->set_young_modulus(330);
  const std::vector<std::string> w = warnings_of(s);
  const std::string hit = matching(
      w, {"materials[0] (soil)", "young_modulus = 330 Pa", "MPa", "3.300e+08 Pa", "v_P = 0.4"});
  EXPECT_NE(hit, "") << all_of(w);
}

TEST(Plausibility, ADensityInTonnesPerCubicMetreIsCaught) {
  v1::Scenario s = free_small();
  s.mutable_materials(0)->set_density(1.75);
  const std::vector<std::string> w = warnings_of(s);
  // v_P = sqrt(M / rho) = 15 km/s: both the density and the speed are named.
  EXPECT_NE(matching(w, {"density = 1.75 kg/m^3", "1750 kg/m^3", "v_P = 150"}), "") << all_of(w);
}

TEST(Plausibility, MaterialsOfSteelAndConcreteAreNotImplausible) {
  v1::Scenario s = free_small();
  s.mutable_materials(0)->set_young_modulus(210e9);
  s.mutable_materials(0)->set_density(7850);
  EXPECT_EQ(matching(warnings_of(s), {"implausible"}), "");
  s.mutable_materials(0)->set_young_modulus(30e9);
  s.mutable_materials(0)->set_density(2400);
  EXPECT_EQ(matching(warnings_of(s), {"implausible"}), "");
}

TEST(Plausibility, APressureFarBeyondSmallStrainsIsCaughtBeforeTheRun) {
  v1::Scenario s = free_small();
  v1::Excitation* e = s.mutable_excitations(0);
  e->set_amplitude(1e13);
  e->mutable_pressure()->set_face(v1::FACE_Z_MAX);
  *e->mutable_pressure()->mutable_rectangle() = v1::Box();
  e->mutable_pressure()->mutable_rectangle()->mutable_max()->set_x(1);
  e->mutable_pressure()->mutable_rectangle()->mutable_max()->set_y(0.5);
  const std::vector<std::string> w = warnings_of(s);
  // p / M = 1e13 / (1750 * 475.8^2) = 2.5e4.
  EXPECT_NE(matching(w, {"excitations[0] (source)", "2.525e+04", "beyond small strains"}), "")
      << all_of(w);
  e->set_amplitude(1000);  // Simulation 2's load: strain 2.5e-6
  EXPECT_EQ(matching(warnings_of(s), {"strains"}), "");
}

TEST(Plausibility, ADamageLoadOrdersOfMagnitudeAboveTheStrengthIsCaught) {
  Result<v1::Scenario> s = load_scenario(LDEM_TEST_DATA_DIR "/small_damage.textproto");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  const std::vector<std::string> plain = warnings_of(s.value());
  EXPECT_EQ(matching(plain, {"rupture strain"}), "") << all_of(plain);
  // A ground 1000 times weaker (G_f 0.05 N/m): the 2 mm source strains it hundreds of
  // times past its rupture strain.
  v1::Scenario weak = s.value();
  weak.mutable_materials(0)->mutable_damage()->set_mean_fracture_energy(0.05);
  const std::vector<std::string> w = warnings_of(weak);
  EXPECT_NE(matching(w, {"times its rupture strain", "no softening"}), "") << all_of(w);
}

TEST(Plausibility, ARickerCutAtItsStartIsCaught) {
  v1::Scenario s = free_small();
  v1::Ricker* ricker = s.mutable_excitations(0)->mutable_time_function()->mutable_ricker();
  ricker->set_peak_frequency(50);
  ricker->set_delay(0.01);  // 0.5 / f: (1 - 2 a) e^-a with a = (pi / 2)^2 = 2.47 is -0.34
  const std::vector<std::string> w = warnings_of(s);
  EXPECT_NE(matching(w, {"excitations[0] (source): the Ricker wavelet starts at 0.3",
                         "at least 1.5 / f = 0.03 s"}),
            "")
      << all_of(w);
  ricker->set_delay(0.03);
  EXPECT_EQ(matching(warnings_of(s), {"Ricker"}), "");
}

TEST(Plausibility, AProbeNoWaveReachesByTheEndTimeIsNamed) {
  v1::Scenario s = free_small();
  // From the source at x = 0.25 to probe A at x = 4.75: 4.5 m, 9.5 ms at v_P = 475.8 m/s.
  s.mutable_time()->set_end_time(0.005);
  const std::vector<std::string> w = warnings_of(s);
  EXPECT_NE(matching(w, {"outputs.probes: no wave reaches A by end_time = 0.005 s"}), "")
      << all_of(w);
  // The line's 9 points run from x = 0.5 to 4.5: a P wave travels 2.38 m in 5 ms, so the
  // points at x = 3.0, 3.5, 4.0 and 4.5 (2.75..4.25 m from the source, and 0.25 below it) are
  // out of reach.
  EXPECT_NE(matching(w, {"outputs.lines (surface): no wave reaches 4 of its 9 points"}), "")
      << all_of(w);
  s.mutable_time()->set_end_time(0.011);
  EXPECT_EQ(matching(warnings_of(s), {"no wave reaches"}), "");
}

TEST(Plausibility, ProbesAndLinePointsInsideTheAbsorbingLayerAreNamed) {
  v1::Scenario s = small_valid();  // absorbing x_max and z_min
  v1::AbsorbingLayer* layer = s.mutable_boundaries()->mutable_absorbing_layer();
  layer->set_thickness(0.5);
  layer->set_peak_damping(300);
  // Probe A at x = 4.75 is 0.25 m from x_max (5 m); the line stays 0.5 m away.
  const std::vector<std::string> w = warnings_of(s);
  EXPECT_NE(matching(w, {"outputs.probes: A (0.25 m from x_max) inside the absorbing layer"}), "")
      << all_of(w);
  EXPECT_EQ(matching(w, {"outputs.lines"}), "") << all_of(w);
  layer->set_thickness(1);
  // Now the line's last point (x = 4.5) is 0.5 m from x_max: inside.
  EXPECT_NE(matching(warnings_of(s), {"outputs.lines (surface): 1 of its 9 points"}), "");
}

TEST(Plausibility, ALayerTakingOverAQuarterOfTheDomainIsSaidWithTheShare) {
  v1::Scenario s = small_valid();  // 3 m deep, absorbing at z_min only
  v1::AbsorbingLayer* layer = s.mutable_boundaries()->mutable_absorbing_layer();
  layer->set_thickness(1);
  layer->set_peak_damping(300);
  const std::vector<std::string> w = warnings_of(s);
  EXPECT_NE(matching(w, {"takes 1 m of the domain's 3 m along z (33.3333 %)"}), "") << all_of(w);
  EXPECT_EQ(matching(w, {"along x"}), "") << all_of(w);  // 1 of 5 m
  layer->set_thickness(0.5);
  EXPECT_EQ(matching(warnings_of(s), {"takes"}), "");
}

TEST(Plausibility, TheReportShowsWhereTheLayerIs) {
  v1::Scenario s = small_valid();
  v1::AbsorbingLayer* layer = s.mutable_boundaries()->mutable_absorbing_layer();
  layer->set_thickness(1);
  layer->set_peak_damping(300);
  const Result<Model> m = validate(s);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  const std::string report = format_report(m.value());
  EXPECT_NE(report.find("layer at x_max (x 4..5 m) z_min (z 0..1 m)"), std::string::npos) << report;
}

TEST(Plausibility, FewerThanTwentyTimeStepsAreWarnedOfByPrepare) {
  v1::Scenario s = free_small();
  s.mutable_time()->set_end_time(3e-3);  // dt is about 0.9 x 6e-4 s for these 0.5 m cells
  Result<Model> m = validate(s);
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  const Result<Prepared> p = prepare(m.value());
  ASSERT_TRUE(p.ok()) << p.status().to_string();
  EXPECT_NE(matching(p->warnings, {"time: only ", " time steps (dt = "}), "")
      << all_of(p->warnings);
  s.mutable_time()->set_end_time(0.05);
  m = validate(s);
  ASSERT_TRUE(m.ok());
  const Result<Prepared> longer = prepare(m.value());
  ASSERT_TRUE(longer.ok());
  EXPECT_EQ(matching(longer->warnings, {"time steps"}), "");
}

}  // namespace
}  // namespace ldem
