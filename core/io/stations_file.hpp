// SPDX-License-Identifier: Apache-2.0
// Receivers listed in a file (Outputs.stations_file): a CSV of name,x,y,z or
// a SPECFEM-style STATIONS file, turned into the scenario's point probes when
// the scenario file is read, so that the validator and the daemon see plain
// probes.
#pragma once

#include <filesystem>

#include "common/status.hpp"
#include "ldem/v1/scenario.pb.h"

namespace ldem {

/// Appends the receivers of `scenario.outputs.stations_file` (relative to
/// `base_dir`) to its probes, in file order with their names, and clears the
/// field; nothing when it is empty. A `.csv` file has the header
/// `name,x,y,z` (m); any other is STATIONS: `STATION NETWORK Y X ELEVATION
/// BURIAL` per line (SPECFEM3D Cartesian: X, Y in m, the receiver BURIAL m
/// below the domain's top; ELEVATION is ignored), `#` comments and blank
/// lines skipped. Errors name the file and line: kNotFound for a missing
/// file, kInvalidArgument (reason STATIONS_FILE) for a malformed line or a
/// file over 16 MiB; the scenario is unchanged then.
Status resolve_stations_file(v1::Scenario& scenario, const std::filesystem::path& base_dir);

}  // namespace ldem
