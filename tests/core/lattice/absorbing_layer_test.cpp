// SPDX-License-Identifier: Apache-2.0
// Reflection from absorbing faces (SPEC 2.4): a P wave at normal incidence and
// a Rayleigh wave against a truncated domain, each against a reference run in
// a domain large enough that nothing returns within the window.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "lattice/absorbing_layer.hpp"
#include "solver/simulation.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

constexpr double kCell = 0.5;  // m
// The paper's ground.
constexpr double kYoung = 0.33e9, kPoisson = 0.25, kDensity = 1750;

// The layer of a test given the wave's material and peak frequency.
using LayerFor = AbsorbingLayerModel (*)(const MaterialModel& ground, double f);
AbsorbingLayerModel no_layer(const MaterialModel&, double) { return {}; }

struct Reflection {
  double amplitude = 0;  // max |reflected| / max |incident|
  double energy = 0;     // sum reflected^2 / sum incident^2
};

struct Measured {
  Reflection reflection;
  double layer_wavelengths = 0;  // thickness / wavelength at the peak frequency
  EnergyLedger ledger;           // of the truncated run
  double residual = 0;           // its energy balance residual / external work
};

// Gives both runs the smaller of their two steps (so that the probes sample
// the same times); returns the steps in `window` (s).
std::uint64_t at_common_step(Prepared& a, Prepared& b, double window) {
  const double dt = std::min(a.time_step.dt, b.time_step.dt);
  a.time_step.dt = b.time_step.dt = dt;
  return std::uint64_t(window / dt);
}

// v of one DOF at every step.
std::vector<double> run_and_probe(const Model& m, Prepared prepared, const NodeRef& node, int axis,
                                  std::uint64_t steps, int threads, Measured* measured = nullptr) {
  auto created = Simulation::create(m, std::move(prepared), {threads});
  if (!created.ok()) {
    ADD_FAILURE() << created.status().to_string();
    return {};
  }
  Simulation& sim = *created.value();
  const std::size_t slot = sim.lattice().grid.slot(node);
  std::vector<double> v(steps);
  for (std::uint64_t n = 0; n < steps; ++n) {
    sim.compute_step();
    sim.commit_step();
    v[n] = sim.state().nodes(node.kind).v[axis][slot];
  }
  if (measured != nullptr) {
    sim.compute_step();
    const EnergyLedger& l = sim.ledger();
    measured->ledger = l;
    measured->residual = (l.external_work - sim.kinetic_energy() - sim.mixed_elastic_energy() -
                          l.damping - l.absorbed) /
                         l.external_work;
  }
  return v;
}

Reflection compare(const std::vector<double>& test, const std::vector<double>& reference) {
  double inc = 0, ref = 0, e_inc = 0, e_ref = 0;
  for (std::size_t n = 0; n < test.size(); ++n) {
    const double d = test[n] - reference[n];
    inc = std::max(inc, std::abs(reference[n]));
    ref = std::max(ref, std::abs(d));
    e_inc += reference[n] * reference[n];
    e_ref += d * d;
  }
  return {ref / inc, e_ref / e_inc};
}

// P wave at normal incidence: a 2 x 2 column with symmetry sides (plane
// motion), a Ricker pressure on the free top, the absorbing bottom 60 m + the
// layer below it; the probe 20 m above the layer. The reference column is
// long enough that its bottom's echo reaches the probe after the window.
Measured p_wave_reflection(LayerFor layer_for) {
  const MaterialModel ground{"ground", kYoung, kPoisson, kDensity, 0.0};
  const double v_p = ground.p_wave_speed();
  const double f = v_p / (20 * kCell);  // 20 cells per wavelength at the peak
  const double wavelength = v_p / f;
  const AbsorbingLayerModel chosen = layer_for(ground, f);
  const double layer = std::ceil(chosen.thickness / kCell) * kCell;
  const double body = 60;  // m from the top to the layer
  const double depth = body + layer;
  const double probe_depth = body - 20;
  const double delay = 1.5 / f;
  // The reflected pulse has passed the probe (it lasts about 2 delays).
  const double window = 2 * delay + (2 * depth - probe_depth) / v_p;
  auto column = [&](double d) {
    const auto nz = std::uint32_t(std::lround(d / kCell));
    Model m = testing::box_model(2, 2, nz, kCell, kYoung, kPoisson, kDensity);
    for (Face face : {Face::XMin, Face::XMax, Face::YMin, Face::YMax}) {
      m.faces[int(face)] = BoundaryKind::Symmetry;
    }
    m.faces[int(Face::ZMin)] = BoundaryKind::Absorbing;
    m.geometry = Geometry::Linearised;
    const double top = nz * kCell;
    m.excitations.push_back(
        {"push", 1e4, TimeFunction(Ricker{f, delay}),
         PressureTarget{Face::ZMax, {{0, 0, top}, {2 * kCell, 2 * kCell, top}}}});
    return m;
  };
  Model test = column(depth);
  test.absorbing_layer = chosen;
  const double ref_depth = depth + window * v_p / 2 + 20;
  Model reference = column(ref_depth);
  Prepared test_prepared = testing::prepared(test),
           reference_prepared = testing::prepared(reference);
  const std::uint64_t steps = at_common_step(test_prepared, reference_prepared, window);
  const auto probe_k = [&](const Model& m) {
    return std::uint32_t(std::lround((m.domain.nz * kCell - probe_depth) / kCell));
  };
  Measured out;
  const std::vector<double> vt = run_and_probe(
      test, std::move(test_prepared), {NodeKind::Corner, 1, 1, probe_k(test)}, 2, steps, 1, &out);
  const std::vector<double> vr =
      run_and_probe(reference, std::move(reference_prepared),
                    {NodeKind::Corner, 1, 1, probe_k(reference)}, 2, steps, 1);
  out.reflection = compare(vt, vr);
  out.layer_wavelengths = test.absorbing_layer.thickness / wavelength;
  return out;
}

// Rayleigh wave: a plane-strain slab (one cell thick in y, symmetry y faces),
// x_min a symmetry plane through a line source (a Ricker pressure on the top
// cell next to it), free top; absorbing x_max and bottom. The probe is on the
// surface 20 m from x_max's layer; the reference slab is large enough that no
// echo (P, the fastest) reaches the probe within the window.
Measured rayleigh_reflection(LayerFor layer_for) {
  const MaterialModel ground{"ground", kYoung, kPoisson, kDensity, 0.0};
  const double v_r = ground.rayleigh_wave_speed(), v_p = ground.p_wave_speed();
  const double f = v_r / (20 * kCell);
  const double wavelength = v_r / f;
  const AbsorbingLayerModel chosen = layer_for(ground, f);
  const double layer = std::ceil(chosen.thickness / kCell) * kCell;
  const double length = 50 + layer, depth = 25 + layer;
  const double probe_x = 30;
  const double delay = 1.5 / f;
  const double window = 2 * delay + (2 * length - probe_x) / v_r;
  auto slab = [&](double x, double z) {
    Model m = testing::box_model(std::uint32_t(std::lround(x / kCell)), 1,
                                 std::uint32_t(std::lround(z / kCell)), kCell, kYoung, kPoisson,
                                 kDensity);
    m.faces = {BoundaryKind::Symmetry, BoundaryKind::Absorbing, BoundaryKind::Symmetry,
               BoundaryKind::Symmetry, BoundaryKind::Absorbing, BoundaryKind::Free};
    m.geometry = Geometry::Linearised;
    const double top = m.domain.nz * kCell;
    m.excitations.push_back({"push", 1e4, TimeFunction(Ricker{f, delay}),
                             PressureTarget{Face::ZMax, {{0, 0, top}, {kCell, kCell, top}}}});
    return m;
  };
  Model test = slab(length, depth);
  test.absorbing_layer = chosen;
  // No P echo back at the probe before the window ends.
  const double reach = window * v_p;
  const double ref_length = (reach + probe_x) / 2 + 5;
  const double ref_depth = std::sqrt(reach * reach / 4 - probe_x * probe_x / 4) + 5;
  Model reference = slab(ref_length, ref_depth);
  Prepared test_prepared = testing::prepared(test),
           reference_prepared = testing::prepared(reference);
  const std::uint64_t steps = at_common_step(test_prepared, reference_prepared, window);
  const auto probe = [&](const Model& m) {
    return NodeRef{NodeKind::Corner, std::uint32_t(std::lround(probe_x / kCell)), 0, m.domain.nz};
  };
  Measured out;
  const std::vector<double> vt =
      run_and_probe(test, std::move(test_prepared), probe(test), 2, steps, 2, &out);
  const std::vector<double> vr =
      run_and_probe(reference, std::move(reference_prepared), probe(reference), 2, steps, 2);
  out.reflection = compare(vt, vr);
  out.layer_wavelengths = test.absorbing_layer.thickness / wavelength;
  return out;
}

void print(const char* label, const Measured& m) {
  std::printf(
      "%s: layer %.2f wavelengths: reflected amplitude %.2f %% of incident, reflected energy "
      "%.3f %%; ledger: absorbed %.4g J of work %.4g J, damping %.3g J, residual %.1e\n",
      label, m.layer_wavelengths, 100 * m.reflection.amplitude, 100 * m.reflection.energy,
      m.ledger.absorbed, m.ledger.external_work, m.ledger.damping, m.residual);
}

// The dashpots alone, for comparison (and as a regression bound).
TEST(AbsorbingBoundary, DashpotsAloneReflectFiveAndTenPercentOfPAndRayleighWaves) {
  const Measured p = p_wave_reflection(no_layer);
  print("P, dashpots only", p);
  EXPECT_LT(p.reflection.amplitude, 0.055);
  const Measured r = rayleigh_reflection(no_layer);
  print("Rayleigh, dashpots only", r);
  EXPECT_LT(r.reflection.amplitude, 0.10);
}

// The default layer (what a scenario that names no layer gets) meets the
// target of 2 %; its dissipation is booked as absorbed, and the ledger closes.
TEST(AbsorbingBoundary, DefaultLayerReflectsAtMostTwoPercentOfANormallyIncidentPWave) {
  const Measured p = p_wave_reflection(default_absorbing_layer);
  print("P, default layer", p);
  EXPECT_LE(p.reflection.amplitude, 0.02);
  EXPECT_NEAR(p.layer_wavelengths, 1.5, 1e-9);
  EXPECT_EQ(p.ledger.damping, 0.0);
  EXPECT_GT(p.ledger.absorbed, 0.5 * p.ledger.external_work);
  EXPECT_LT(std::abs(p.residual), 1e-12);
}

TEST(AbsorbingBoundary, DefaultLayerReflectsAtMostTwoPercentOfARayleighWave) {
  const Measured r = rayleigh_reflection(default_absorbing_layer);
  print("Rayleigh, default layer", r);
  EXPECT_LE(r.reflection.amplitude, 0.02);
  EXPECT_EQ(r.ledger.damping, 0.0);
  EXPECT_LT(std::abs(r.residual), 1e-12);
}

}  // namespace
}  // namespace ldem
