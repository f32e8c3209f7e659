// SPDX-License-Identifier: Apache-2.0
// Traces as one CSV table: a column per trace beside the time.
#pragma once

#include <string>
#include <vector>

#include "export/trace.hpp"

namespace ldem::cli {

/// `# ` comment lines (the source file, the quantity and its units, each
/// receiver's position), then a header `time [s],<station>.<x|y|z> [units],...`
/// and one row per sample, every number with 17 significant digits. The
/// traces share one time axis (those of one result file do), which need not
/// be even.
std::string csv_file(const std::vector<Trace>& traces, const std::string& source);

}  // namespace ldem::cli
