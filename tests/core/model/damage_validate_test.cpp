// SPDX-License-Identifier: Apache-2.0
// validate() for damage and loading stages: the derived Eq. 7-12 values
// (SPEC 4's numbers), stage windows in run time, and every bad input named.
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "io/scenario_file.hpp"
#include "model/report.hpp"
#include "model/validate.hpp"
#include "support/scenario_files.hpp"

namespace ldem {
namespace {

// Section 4's damage parameters on the ground material.
v1::Scenario with_damage() {
  v1::Scenario s = small_valid();
  v1::DamageParameters* d = s.mutable_materials(0)->mutable_damage();
  d->set_mean_fracture_energy(50);
  d->set_fracture_energy_cv(0.8);
  d->set_peak_strain(1.5e-4);
  d->mutable_correlation_length()->set_x(0.5);
  d->mutable_correlation_length()->set_y(0.5);
  d->mutable_correlation_length()->set_z(0.5);
  d->set_seed(3);
  return s;
}

// Two stages: the source in the first, a pressure in the second.
v1::Scenario with_stages() {
  v1::Scenario s = small_valid();
  v1::Stage* first = s.add_stages();
  first->set_name("pulse");
  first->set_duration(0.02);
  *first->add_excitations() = s.excitations(0);
  v1::Stage* second = s.add_stages();
  second->set_name("burst");
  second->set_duration(0.03);
  v1::Excitation* p = second->add_excitations();
  const bool parsed = google::protobuf::TextFormat::ParseFromString(
      R"pb(name: "surface"
           amplitude: 1e5
           time_function { sine_burst { frequency: 50 start_time: 0 end_time: 0.02 } }
           pressure {
             face: FACE_Z_MAX
             rectangle {
               min { x: 0 y: -0.5 }
               max { x: 1 y: 0.5 }
             }
           })pb",
      p);
  EXPECT_TRUE(parsed);
  s.clear_excitations();
  s.mutable_time()->set_end_time(0);
  return s;
}

std::string problems(const Result<Model>& r) { return r.ok() ? "" : r.status().to_string(); }

bool has_violation(const Result<Model>& r, const std::string& field, const std::string& text) {
  if (r.ok()) return false;
  for (const FieldViolation& v : r.status().violations()) {
    if (v.field == field && v.reason.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(ValidateDamage, DerivesTheSectionFourValues) {
  const Result<Model> m = validate(with_damage());
  ASSERT_TRUE(m.ok()) << problems(m);
  ASSERT_EQ(m->report.damage.size(), 1u);
  const ModelReport::Damage& d = m->report.damage[0];
  // SPEC 4: d_eq = 6.73 m, eps_r = 1.38e-3 longitudinal and 1.63e-3 diagonal.
  EXPECT_NEAR(d.characteristic_length, 50 / (0.33e9 * 1.5e-4 * 1.5e-4), 1e-9);
  EXPECT_NEAR(d.characteristic_length, 6.73, 0.005);
  EXPECT_NEAR(d.peak_strain, 1.5e-4, 1e-12);
  EXPECT_NEAR(d.rupture_strain_longitudinal, 1.38e-3, 0.005e-3);
  EXPECT_NEAR(d.rupture_strain_diagonal, 1.63e-3, 0.005e-3);
  EXPECT_NEAR(d.area_ratio_longitudinal, 3.0 / 22 / 0.4, 1e-12);
  const std::string text = format_report(m.value());
  EXPECT_NE(text.find("d_eq = 6.73"), std::string::npos) << text;
  EXPECT_NE(text.find("eps_r = 0.001377"), std::string::npos) << text;
  ASSERT_TRUE(m->materials[0].damage.has_value());
  EXPECT_EQ(m->materials[0].damage->seed, 3u);
}

TEST(ValidateDamage, WarnsWhenCellsAreTooLargeForTheCharacteristicLength) {
  v1::Scenario s = with_damage();
  s.mutable_materials(0)->mutable_damage()->set_characteristic_length(0.2);
  const Result<Model> m = validate(s);
  ASSERT_TRUE(m.ok()) << problems(m);
  bool warned = false;
  for (const std::string& w : m->report.warnings)
    warned |= w.find("eps_r <= eps_p") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(ValidateDamage, PoissonRatioBelowAQuarterWithDamageNamesTheFieldAndTheWayOut) {
  // The dilatation lattice's modulus lambda - mu is negative below 1/4:
  // elastic it is stable, with damage it is refused (docs/poisson.md).
  v1::Scenario s = with_damage();
  s.mutable_materials(0)->set_poisson_ratio(0.2);
  const Result<Model> refused = validate(s);
  EXPECT_TRUE(has_violation(refused, "materials[0].poisson_ratio", "below 0.25 with damage"))
      << problems(refused);
  EXPECT_TRUE(has_violation(refused, "materials[0].poisson_ratio", "POISSON_MODEL_BARS_ONLY"));
  s.mutable_materials(0)->set_poisson_model(v1::POISSON_MODEL_BARS_ONLY);
  EXPECT_TRUE(validate(s).ok()) << problems(validate(s));
  s.mutable_materials(0)->set_poisson_model(v1::POISSON_MODEL_DILATATION);
  s.mutable_materials(0)->set_poisson_ratio(0.35);
  EXPECT_TRUE(validate(s).ok()) << problems(validate(s));
  s.mutable_materials(0)->clear_damage();
  s.mutable_materials(0)->set_poisson_ratio(0.1);
  EXPECT_TRUE(validate(s).ok()) << problems(validate(s));
}

TEST(ValidateDamage, BadParametersNameTheirField) {
  const std::string base = "materials[0].damage.";
  auto check = [&](auto mutate, const std::string& field, const std::string& text) {
    v1::Scenario s = with_damage();
    mutate(*s.mutable_materials(0)->mutable_damage());
    const Result<Model> m = validate(s);
    EXPECT_TRUE(has_violation(m, base + field, text)) << field << ": " << problems(m);
  };
  check([](v1::DamageParameters& d) { d.set_fracture_energy_cv(0); }, "fracture_energy_cv", "> 0");
  check([](v1::DamageParameters& d) { d.set_fracture_energy_cv(-0.5); }, "fracture_energy_cv",
        "> 0");
  check([](v1::DamageParameters& d) { d.set_fracture_energy_cv(20); }, "fracture_energy_cv",
        "at most 10");
  check([](v1::DamageParameters& d) { d.set_mean_fracture_energy(-50); }, "mean_fracture_energy",
        "> 0");
  check([](v1::DamageParameters& d) { d.mutable_correlation_length()->set_y(0); },
        "correlation_length.y", "> 0");
  check([](v1::DamageParameters& d) { d.mutable_correlation_length()->set_z(-1); },
        "correlation_length.z", "> 0");
  check([](v1::DamageParameters& d) { d.set_peak_strain(0); }, "peak_strain", "> 0");
  check([](v1::DamageParameters& d) { d.set_characteristic_length(-1); }, "characteristic_length",
        "> 0");
  check([](v1::DamageParameters& d) { d.clear_characteristic(); }, "characteristic", "must be set");
}

TEST(ValidateStages, WindowsAreInRunTimeAndEndTimeIsTheirSum) {
  const Result<Model> m = validate(with_stages());
  ASSERT_TRUE(m.ok()) << problems(m);
  EXPECT_DOUBLE_EQ(m->end_time, 0.05);
  ASSERT_EQ(m->stages.size(), 2u);
  EXPECT_EQ(m->stages[1].name, "burst");
  EXPECT_DOUBLE_EQ(m->stages[1].start_time, 0.02);
  ASSERT_EQ(m->excitations.size(), 2u);
  const ExcitationModel& source = m->excitations[0];
  const ExcitationModel& burst = m->excitations[1];
  EXPECT_EQ(burst.stage, 1u);
  // The source's burst (0.02..0.12 s in stage time) is cut at its stage's end,
  // and its node released there; the second stage's burst starts at 0.02 s.
  EXPECT_EQ(source.value(0.021), 0.0);
  const auto& target = std::get<PrescribedDisplacementTarget>(source.target);
  ASSERT_TRUE(target.release_time.has_value());
  EXPECT_DOUBLE_EQ(*target.release_time, 0.02);
  EXPECT_EQ(burst.value(0.019), 0.0);
  EXPECT_DOUBLE_EQ(burst.value(0.025), TimeFunction(SineBurst{50, 0, 0.02})(0.005));
  EXPECT_NE(format_report(m.value()).find("burst: 0.02..0.05 s"), std::string::npos)
      << format_report(m.value());
}

TEST(ValidateStages, BadStagesNameTheirField) {
  {
    v1::Scenario s = with_stages();
    s.mutable_stages(1)->set_duration(0);
    EXPECT_TRUE(has_violation(validate(s), "stages[1].duration", "> 0"));
  }
  {
    v1::Scenario s = with_stages();
    s.mutable_stages(0)->clear_duration();
    EXPECT_TRUE(has_violation(validate(s), "stages[0].duration", "> 0"));
  }
  {
    v1::Scenario s = with_stages();
    s.mutable_stages(1)->set_name("pulse");
    EXPECT_TRUE(has_violation(validate(s), "stages[1].name", "duplicates stages[0].name"));
  }
  {
    v1::Scenario s = with_stages();
    s.mutable_time()->set_end_time(0.3);
    EXPECT_TRUE(has_violation(validate(s), "time.end_time", "total duration 0.05"));
  }
  {
    v1::Scenario s = with_stages();
    *s.add_excitations() = s.stages(0).excitations(0);
    EXPECT_TRUE(has_violation(validate(s), "excitations", "must be empty when stages are given"));
  }
  {
    v1::Scenario s = with_stages();
    s.mutable_stages(1)->mutable_excitations(0)->set_amplitude(std::nan(""));
    EXPECT_TRUE(has_violation(validate(s), "stages[1].excitations[0].amplitude", "finite"));
  }
}

}  // namespace
}  // namespace ldem
