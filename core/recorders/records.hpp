// SPDX-License-Identifier: Apache-2.0
// What the recorders hold in memory until the result file is written: the
// record types that the writer writes, the reader reads back and the
// analyses take.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "lattice/lattice_grid.hpp"
#include "model/model.hpp"

namespace ldem {

/// The energy balance (J) sampled at half steps t_{n+1/2}: kinetic from
/// v^{n+1/2}, elastic in the mixed form of u^n and u^{n+1}; the integrals
/// (damping, absorbed, fracture, external work) summed over the steps so far.
/// residual = external_work - (kinetic + elastic + damping + absorbed + fracture).
struct EnergySeries {
  std::vector<double> time;  // s
  std::vector<double> kinetic, elastic, damping, absorbed;
  std::vector<double> fracture;  // dissipated by bar damage
  std::vector<double> external_work, residual;
  std::size_t size() const { return time.size(); }
};

/// One series of EnergySeries and its name (in the result file's /energy and
/// in checkpoints).
struct EnergyField {
  const char* name;
  std::vector<double> EnergySeries::*values;
};
/// Every series, time first: the one list the writer and the energy
/// recorder's checkpoint walk.
inline constexpr std::array<EnergyField, 8> kEnergyFields{{
    {"time", &EnergySeries::time},
    {"kinetic", &EnergySeries::kinetic},
    {"elastic", &EnergySeries::elastic},
    {"damping", &EnergySeries::damping},
    {"absorbed", &EnergySeries::absorbed},
    {"fracture", &EnergySeries::fracture},
    {"external_work", &EnergySeries::external_work},
    {"residual", &EnergySeries::residual},
}};

/// One recorded node: which node, and where it really is.
struct RecordedNode {
  NodeRef node;
  Vec3 position;   // m: the node's position in the undeformed lattice
  Vec3 requested;  // m: the point the scenario asked for
};

/// Histories at one node: displacement u^n and velocity (v^{n-1/2} + v^{n+1/2}) / 2
/// at t_n, one row per sample.
struct ProbeRecord {
  std::string name;
  RecordedNode node;
  std::vector<double> time;
  std::vector<std::array<double, 3>> displacement, velocity;
  /// (v^{n+1/2} - v^{n-1/2}) / dt: the scheme's own acceleration at t_n.
  std::vector<std::array<double, 3>> acceleration;
};

/// Histories along a line: `nodes.size()` points, per sample all points;
/// displacement[s * nodes.size() + p] is point p at sample s.
struct LineRecord {
  std::string name;
  std::vector<RecordedNode> nodes;
  std::vector<double> time;
  std::vector<std::array<double, 3>> displacement, velocity;

  std::size_t point_count() const { return nodes.size(); }
  std::size_t sample_count() const { return time.size(); }
};

/// A full-field snapshot at t_n. Grids are x fastest, then y, then z, as
/// (nz+1, ny+1, nx+1, 3) for corners and (nz, ny, nx, 3) for centres.
struct Snapshot {
  double time = 0;
  std::uint64_t step = 0;
  std::vector<double> corner_displacement, corner_velocity;
  std::vector<double> centre_displacement, centre_velocity;
};

/// Facts about the run for the result file's attributes.
struct RunInfo {
  double dt = 0;        // s
  double dt_limit = 0;  // s
  std::uint64_t steps = 0;
  double end_time = 0;  // s: simulated time reached
  double wall_seconds = 0;
  double kernel_seconds = 0;  // of wall_seconds, in the time steps (Simulation::compute_step)
  int threads = 1;
  double bar_updates_per_second = 0;
  double max_relative_residual = 0;  // max |residual| / max(external work so far)
  std::string geometry;              // "nonlinear" or "linearised"
};

/// The bars' damage at the end of the run (SPEC 2.3), one entry per bar of a
/// damageable material, ordered by family, then start slot. Bar directions
/// and lengths follow from the family (docs/results.md).
struct DamageRecord {
  std::vector<std::uint8_t> family;                 // BarFamily
  std::vector<std::uint32_t> start_node;            // (i, j, k) of the start node, 3 per bar
  std::vector<double> midpoint;                     // m, 3 per bar
  std::vector<double> fracture_energy;              // N/m: G_f realised by the bar
  std::vector<double> fracture_area;                // m^2: A* times the bar's share (boundary bars)
  std::vector<double> peak_strain, rupture_strain;  // eps_p, eps_r
  std::vector<double> max_strain;                   // kappa: the largest tensile strain reached
  std::vector<double> stiffness_ratio;              // E_secant / E_intact: the damage index
  std::vector<std::uint8_t> broken;                 // 1 once kappa >= eps_r
  std::vector<double> break_time;                   // s; NaN for bars that did not break
  double dissipated = 0;                            // J: sum of the bars' fracture energy so far
  /// Detached nodes (every bar broken, docs/damage.md), D of them, by kind then slot.
  struct Detached {
    std::vector<std::uint8_t> kind;         // 0 corner, 1 centre
    std::vector<std::uint32_t> node_index;  // (i, j, k), 3 per node
    std::vector<double> position;           // m: undeformed, 3 per node
    std::vector<double> displacement;       // m: at the end of the run, 3 per node
    std::vector<double> detach_time;        // s: when its last bar broke
  } detached;
  bool empty() const { return family.empty(); }
};

/// Everything the recorders hand over at the end of a run.
struct RunRecords {
  EnergySeries energy;
  DamageRecord damage;
  std::vector<ProbeRecord> probes;
  std::vector<LineRecord> lines;
};

}  // namespace ldem
