// SPDX-License-Identifier: Apache-2.0
// SEED naming of exported traces (SEED manual, appendix A): a channel code
// of band (from the sample rate), instrument X (synthetic, as SPECFEM writes)
// and orientation E, N, Z for x, y, z; station codes of at most 5 capitals
// and digits.
#pragma once

#include <string>
#include <vector>

namespace ldem::cli {

/// The channel code of a trace sampled every `delta` s along `axis`, e.g.
/// "FXZ": band J at 5000 Hz and above (FDSN's extension), F 1000-5000,
/// C 250-1000, H 80-250, B 10-80, M 1-10, L below.
std::string channel_code(double delta, int axis);

/// A station code for each name, in order: the name itself in capitals when
/// it is 1 to `longest` letters and digits and unique, else S0001, S0002, ...
/// (SEED's station field holds 5, SAC's KSTNM 8).
std::vector<std::string> station_codes(const std::vector<std::string>& names,
                                       std::size_t longest = 5);

}  // namespace ldem::cli
