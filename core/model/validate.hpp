// SPDX-License-Identifier: Apache-2.0
// Scenario -> Model: every check a scenario must pass before anything runs,
// each problem reported with its field path (SPEC 5, STYLE 2.3).
#pragma once

#include <cstdint>

#include "common/status.hpp"
#include "ldem/v1/scenario.pb.h"
#include "model/model.hpp"

namespace ldem {

/// Checks `scenario` and converts it to a Model. Pure: no I/O, no globals.
///
/// Every problem found is collected (validation does not stop at the first)
/// as a FieldViolation whose `field` is the path of the offending field
/// (`domain.cell_size`, `materials[1].poisson_ratio`,
/// `excitations[0].time_function.sine_burst.end_time`, `outputs.probes[2].point`)
/// and whose `reason` says what is wrong and shows the value
/// (`must be > 0, got -0.5`). Any problem gives Status::invalid_argument with
/// all of them.
///
/// The checks that need the assembled lattice (the stability limit against
/// `time.fixed_dt`, prescribed displacements on held DOFs, a model where
/// nothing can move) are prepare()'s (solver/prepare.hpp).
///
/// On success the Model holds the scenario in plain SI structs:
/// `cell_material` filled from the regions (later regions win, ground
/// elsewhere), damping ratios as true ratios at f_p (halved under
/// DAMPING_CONVENTION_PAPER_EQ6, SPEC 4), defaults applied
/// (safety_factor 0.9, energy_interval end_time / 1000, release_time the time
/// function's end), snapshot times sorted, `scenario_text` the canonical text
/// format, and `report` what follows from the fields and the grid: counts,
/// memory estimate, lambda_min, cells per wavelength, the damage constants
/// and warnings (its time step is left to prepare()).
///
/// Cost: proportional to the number of cells (the cell material map), not
/// to the lattice: cheap enough for an admission check.
Result<Model> validate(const v1::Scenario& scenario);

/// The most nodes a scenario may have (a hard cap of the lattice's 32-bit
/// indexing, not a server limit).
inline constexpr std::uint64_t kMaxNodes = std::uint64_t{1} << 31;
/// The most snapshot times a scenario may request.
inline constexpr int kMaxSnapshots = 1000;
/// Caps on what a scenario may hold, checked before anything loops over it
/// (a request is small; these keep one from pinning a core or filling a disk).
inline constexpr std::size_t kMaxNameBytes = 256;  // every name: scenario, material, probe, ...
inline constexpr std::size_t kMaxDescriptionBytes = 64 * 1024;
inline constexpr int kMaxProbes = 5000;
inline constexpr int kMaxLines = 1000;
inline constexpr std::uint32_t kMaxLinePoints = 100000;        // per line
inline constexpr std::uint64_t kMaxTotalLinePoints = 1000000;  // all lines together
/// Young's modulus above this is refused: diamond's is 1.2e12 Pa, and the
/// lattice's stiffness times its strains must stay far inside double range.
inline constexpr double kMaxYoungModulus = 1e15;
/// Densities above this are refused (osmium's is 22,590 kg/m^3).
inline constexpr double kMaxDensity = 1e5;
/// Cell sizes outside [kMinCellSize, kMaxCellSize] m are refused: the nodes'
/// masses (rho L^3) and the bars' stiffnesses must stay well inside double range.
inline constexpr double kMinCellSize = 1e-6;
inline constexpr double kMaxCellSize = 1e6;
/// Below this many cells per shortest wavelength a warning is given
/// (Aberg's rule, used in the paper).
inline constexpr double kMinCellsPerWavelength = 8;

}  // namespace ldem
