// SPDX-License-Identifier: Apache-2.0
// The XDMF sidecar of a result file (`<name>.xmf` beside `<name>.h5`), so that
// ParaView and VisIt open the lattice, the material map and the node
// snapshots over time with no plugin (docs/derived.md, "ParaView").
#pragma once

#include <filesystem>

#include "common/status.hpp"

namespace ldem {

/// `result_file` with its extension replaced by `.xmf`.
std::filesystem::path xdmf_sidecar_path(const std::filesystem::path& result_file);

/// Describes a finished result file in XDMF 2 (read by ParaView's "XDMF
/// Reader", vtkXdmfReader) and writes it to xdmf_sidecar_path(result_file)
/// whole or not at all: a temporary file, fsync, rename, fsync of the
/// directory. The sidecar names the result file by its file name only, so the
/// two can be moved together. Two structured grids: the corner nodes
/// (with the cells' material index as cell data) and the centre nodes, each a
/// temporal collection of the snapshots' displacement and velocity; without
/// snapshots, the corner grid with the material map alone. A damage run adds
/// `bars`, its damageable bars as points at their midpoints with the
/// stiffness ratio, broken flag, family and break time of /damage.
///
/// Errors name the file: those of reading the result file (kNotFound,
/// kDataLoss), kUnavailable for the sidecar's own I/O.
Status write_xdmf_sidecar(const std::filesystem::path& result_file);

}  // namespace ldem
