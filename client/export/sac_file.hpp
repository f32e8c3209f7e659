// SPDX-License-Identifier: Apache-2.0
// A trace as a binary SAC file (header version 6, little-endian, as SAC,
// ObsPy and SPECFEM write it on x86): 632 bytes of header, then the samples
// as float32.
#pragma once

#include <string>

#include "export/trace.hpp"

namespace ldem::cli {

/// The bytes of the SAC file of `trace`: DELTA, B, E, NPTS, evenly spaced
/// time series (IFTYPE ITIME, LEVEN true) of displacement, velocity or
/// acceleration (IDEP IDISP, IVEL, IACC), DEPMIN/DEPMAX/DEPMEN, the
/// reference time 1970-001 00:00:00.000 as t = 0 of the run (IZTYPE IB), the
/// station KSTNM `station` (at most 8 characters), KNETWK `network`,
/// KCMPNM `channel`, CMPAZ/CMPINC of the axis (x east, y north, z up). The
/// lattice is Cartesian, so the receiver's x, y, z (m) are USER0-2 (KUSER0-2
/// say so) and STEL is z; STLA/STLO stay undefined, as does every header
/// field not named here (-12345).
/// The samples stay in SI (m, m/s, m/s^2), not SAC's nanometres.
std::string sac_file(const Trace& trace, const std::string& network, const std::string& station,
                     const std::string& channel);

}  // namespace ldem::cli
