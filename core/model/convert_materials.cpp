// SPDX-License-Identifier: Apache-2.0
// The scenario's materials (with their damage parameters, Eq. 12) and the
// damping convention (SPEC 4).
#include "model/conversion.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "model/validate.hpp"

namespace ldem {
namespace {

// CV_Gf above 10 means a Weibull shape below 0.23: almost every bar at zero strength.
constexpr double kMaxFractureEnergyCv = 10.0;

DamageModel check_damage(Conversion& c, const std::string& path, const v1::DamageParameters& p,
                         double young_modulus) {
  DamageModel d;
  d.mean_fracture_energy = p.mean_fracture_energy();
  d.fracture_energy_cv = p.fracture_energy_cv();
  d.seed = p.seed();
  const bool mean_ok = c.positive(path + ".mean_fracture_energy", p.mean_fracture_energy());
  if (c.positive(path + ".fracture_energy_cv", p.fracture_energy_cv()) &&
      p.fracture_energy_cv() > kMaxFractureEnergyCv) {
    c.add(path + ".fracture_energy_cv",
          "must be at most " + num(kMaxFractureEnergyCv) +
              " (beyond it the Weibull shape is below 0.23: almost every bar at zero strength), "
              "got " +
              num(p.fracture_energy_cv()));
  }
  switch (p.characteristic_case()) {
    case v1::DamageParameters::kCharacteristicLength:
      if (c.positive(path + ".characteristic_length", p.characteristic_length())) {
        d.characteristic_length = p.characteristic_length();
      }
      break;
    case v1::DamageParameters::kPeakStrain:
      // Eq. 12: eps_p = sqrt(mu_Gf / (E d_eq)).
      if (c.positive(path + ".peak_strain", p.peak_strain()) && mean_ok && young_modulus > 0) {
        d.characteristic_length =
            p.mean_fracture_energy() / (young_modulus * p.peak_strain() * p.peak_strain());
      }
      break;
    case v1::DamageParameters::CHARACTERISTIC_NOT_SET:
      c.add(path + ".characteristic",
            "must be set: characteristic_length (d_eq, m) or peak_strain (eps_p, Eq. 12)");
      break;
  }
  const v1::Vec3& lc = p.correlation_length();
  c.positive(path + ".correlation_length.x", lc.x());
  c.positive(path + ".correlation_length.y", lc.y());
  c.positive(path + ".correlation_length.z", lc.z());
  d.correlation_length = to_vec(lc);
  return d;
}

// The largest nu of the dilatation lattice: its verification (docs/poisson.md)
// covers up to here; positive definite to 0.49 by the research note's zone scan.
constexpr double kMaxDilatationPoissonRatio = 0.45;

// Checks nu against the lattice that will carry it; returns whether that is
// the dilatation lattice.
bool check_poisson(Conversion& c, const std::string& path, const v1::Material& p) {
  const double nu = p.poisson_ratio();
  const std::string field = path + ".poisson_ratio";
  switch (p.poisson_model()) {
    case v1::POISSON_MODEL_UNSPECIFIED:
    case v1::POISSON_MODEL_DILATATION:
      if (!std::isfinite(nu) || !(nu >= 0) || !(nu <= kMaxDilatationPoissonRatio)) {
        c.add(field, "must be in [0, " + num(kMaxDilatationPoissonRatio) +
                         "] for the dilatation lattice (poisson_model), got " + num(nu));
      } else if (nu < 0.25 && p.has_damage()) {
        // Below 1/4 the dilatation modulus lambda - mu is negative: elastic
        // bars stay stable, but once bars soften the energy has no lower bound.
        c.add(field, "is " + num(nu) +
                         ", below 0.25 with damage: the dilatation lattice would need a negative "
                         "volumetric modulus (lambda - mu < 0), unbounded once bars break; the "
                         "right-angle springs that cover nu < 0.25 with damage are not built. Use "
                         "nu >= 0.25, or poisson_model: POISSON_MODEL_BARS_ONLY (Eq. 1-4, "
                         "anisotropic)");
      }
      return true;
    case v1::POISSON_MODEL_BARS_ONLY:
      if (!std::isfinite(nu) || !(nu > -1) || !(nu < 0.5)) {
        c.add(field, "must be in (-1, 0.5), got " + num(nu));
      } else if (!(nu > 0)) {
        // Eq. 2 and 4: the diagonal bars' stiffness is (4 delta / 3) phi E L with
        // delta = 9 nu / (4 - 8 nu), zero at nu = 0 and negative below: the
        // lattice would have no shear stiffness (a mechanism) or be unstable.
        c.add(field,
              "must be > 0 for the bars-only lattice, got " + num(nu) +
                  ": its diagonal bars' stiffness (Eq. 2, delta = 9 nu/(4 - 8 nu)) would "
                  "be " +
                  (nu == 0 ? "zero, leaving no shear stiffness" : "negative, an unstable lattice"));
      }
      return false;
    default:
      c.add(path + ".poisson_model",
            "unknown value " + std::to_string(static_cast<int>(p.poisson_model())));
      return true;
  }
}

}  // namespace

void convert_materials(Conversion& c) {
  if (c.s.materials_size() == 0) {
    c.add("materials", "at least one material is required, got none");
  }
  if (c.s.materials_size() >= kRemovedCell) {
    c.add("materials", "at most 65534 materials, got " + std::to_string(c.s.materials_size()));
  }
  for (int i = 0; i < c.s.materials_size(); ++i) {
    const v1::Material& p = c.s.materials(i);
    const std::string path = at("materials", i);
    if (p.name().empty()) {
      c.add(path + ".name", "must not be empty");
    } else if (!c.short_text(path + ".name", p.name(), kMaxNameBytes)) {
      // too long to be a name: not indexed
    } else if (const auto it = c.material_index.find(p.name()); it != c.material_index.end()) {
      c.add(path + ".name",
            "duplicates materials[" + std::to_string(it->second) + "].name " + quoted(p.name()));
    } else if (i <= std::numeric_limits<std::uint16_t>::max()) {
      c.material_index.emplace(p.name(), static_cast<std::uint16_t>(i));
    }
    if (c.positive(path + ".young_modulus", p.young_modulus()) &&
        p.young_modulus() > kMaxYoungModulus) {
      c.add(path + ".young_modulus", "must be at most " + num(kMaxYoungModulus) +
                                         " Pa (diamond's is 1.2e12), got " +
                                         num(p.young_modulus()) + ": is it in Pa?");
    }
    const bool dilatation = check_poisson(c, path, p);
    if (c.positive(path + ".density", p.density()) && p.density() > kMaxDensity) {
      c.add(path + ".density", "must be at most " + num(kMaxDensity) +
                                   " kg/m^3 (osmium's is 22590), got " + num(p.density()));
    }
    c.non_negative(path + ".damping_ratio", p.damping_ratio());
    MaterialModel m;
    m.name = p.name();
    m.young_modulus = p.young_modulus();
    m.poisson_ratio = p.poisson_ratio();
    m.density = p.density();
    m.damping_ratio = p.damping_ratio();
    m.dilatation_lattice = dilatation;
    if (p.has_damage()) m.damage = check_damage(c, path + ".damage", p.damage(), p.young_modulus());
    c.model.materials.push_back(std::move(m));
  }
}

void convert_damping(Conversion& c) {
  const v1::Damping& d = c.s.damping();
  const double f_p = d.reference_frequency();
  int damped = -1;
  for (int i = 0; i < c.s.materials_size(); ++i) {
    if (c.s.materials(i).damping_ratio() > 0) {
      damped = i;
      break;
    }
  }
  if (!std::isfinite(f_p) || !(f_p >= 0)) {
    c.add("damping.reference_frequency", "must be >= 0 and finite, got " + num(f_p));
  } else if (damped >= 0 && !(f_p > 0)) {
    c.add("damping.reference_frequency", "must be > 0 when a material is damped (" +
                                             at("materials", damped) + " has damping_ratio " +
                                             num(c.s.materials(damped).damping_ratio()) +
                                             "), got " + num(f_p));
  }
  c.model.reference_frequency = f_p;
  double factor = 1;
  switch (d.convention()) {
    case v1::DAMPING_CONVENTION_UNSPECIFIED:
    case v1::DAMPING_CONVENTION_TRUE_RATIO:
      break;
    case v1::DAMPING_CONVENTION_PAPER_EQ6:
      // SPEC 4: Eq. 6 as printed, C = 2 pi xi f_p M, is a true ratio of xi / 2.
      factor = 0.5;
      break;
    default:
      c.add("damping.convention",
            "unknown convention value " + std::to_string(static_cast<int>(d.convention())));
  }
  for (MaterialModel& m : c.model.materials) {
    m.damping_ratio *= factor;
  }
}

}  // namespace ldem
