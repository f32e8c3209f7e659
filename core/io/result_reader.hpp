// SPDX-License-Identifier: Apache-2.0
// Reading back what the analyses need from a result file (the layout is
// docs/results.md): one line probe's history, and /model attributes.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.hpp"
#include "recorders/records.hpp"

namespace ldem {

/// Reads /lines/<line> of a finished result file into the record the probe
/// recorder wrote: time, each node's position and requested point, and
/// displacement and velocity (the node indices are not read).
///
/// Errors name the file and the dataset: kNotFound when the file does not
/// exist or has no such line (the message lists the lines it has);
/// kInvalidArgument for an empty line name or one containing '/'; kDataLoss
/// when the file is not a readable HDF5 result file of format version 1, or a
/// dataset is missing or has the wrong shape. HDF5's automatic error printing
/// is turned off on the calling thread. Thread-safe only with a thread-safe
/// HDF5 build.
Result<LineRecord> read_line(const std::filesystem::path& file, std::string_view line);

/// Reads /probes/<probe> whole: its node's position, time,
/// displacement, velocity and acceleration (empty in files written before it
/// was recorded). Errors as read_line's; kNotFound lists the probes there are.
Result<ProbeRecord> read_probe(const std::filesystem::path& file, std::string_view probe);

/// The names of a result file's point probes or line probes (`group` "probes"
/// or "lines"), in name order; empty when it has none.
Result<std::vector<std::string>> record_names(const std::filesystem::path& file,
                                              std::string_view group);

/// Reads /energy whole: every series of the energy balance (docs/results.md).
/// Errors as read_line's (a missing /energy or series is kDataLoss).
Result<EnergySeries> read_energy(const std::filesystem::path& file);

/// The midpoints (m) of the bars /damage marks broken, in the file's bar
/// order; empty when the file has no /damage (no material with damage).
/// Errors as read_line's.
Result<std::vector<Vec3>> read_broken_bar_midpoints(const std::filesystem::path& file);

/// /scenario/text: the scenario the run computed, in canonical text format.
/// Errors as read_line's (a missing dataset is kDataLoss).
Result<std::string> read_scenario_text(const std::filesystem::path& file);

/// Reads one scalar numeric attribute of /model (e.g. "lambda_min", "dt"),
/// converted to double.
/// kNotFound when the file or the attribute does not exist, kDataLoss when the
/// file is unreadable or the attribute is not one number. As read_line for the
/// rest.
Result<double> read_model_attribute(const std::filesystem::path& file, std::string_view name);

}  // namespace ldem
