// SPDX-License-Identifier: Apache-2.0
// Traces as miniSEED (SEED 2.4 data records, through Debian's libmseed):
// what seismological tools read natively.
#pragma once

#include <string>
#include <vector>

#include "common/status.hpp"
#include "export/trace.hpp"

namespace ldem::cli {

struct SeedName {
  std::string network, station, location, channel;
};

/// The bytes of a miniSEED file holding each trace with its SEED name, in
/// 4096-byte records of float64 samples (encoding 5, big-endian), a
/// Blockette 100 carrying the exact sample rate (the header's factor and
/// multiplier round rates such as 1/dt), start times from 1970-01-01T00:00:00
/// as t = 0 of the run, to the microsecond. kInternal if libmseed fails.
Result<std::string> mseed_file(const std::vector<Trace>& traces,
                               const std::vector<SeedName>& names);

}  // namespace ldem::cli
