// SPDX-License-Identifier: Apache-2.0
#include "export/seed_codes.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>

namespace ldem::cli {

std::string channel_code(double delta, int axis) {
  const double rate = 1 / delta;
  const char band = rate >= 5000   ? 'J'
                    : rate >= 1000 ? 'F'
                    : rate >= 250  ? 'C'
                    : rate >= 80   ? 'H'
                    : rate >= 10   ? 'B'
                    : rate > 1     ? 'M'
                                   : 'L';
  return {band, 'X', "ENZ"[axis]};
}

std::vector<std::string> station_codes(const std::vector<std::string>& names, std::size_t longest) {
  std::vector<std::string> codes;
  std::set<std::string> used;
  auto usable = [longest](std::string code) {
    if (code.empty() || code.size() > longest) return std::string();
    for (char& c : code) {
      if (!std::isalnum(static_cast<unsigned char>(c))) return std::string();
      c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    return code;
  };
  // Names that are codes already keep them; the rest are numbered after.
  for (const std::string& name : names) {
    std::string code = usable(name);
    if (!code.empty() && !used.insert(code).second) code.clear();
    codes.push_back(code);
  }
  int next = 1;
  for (std::string& code : codes) {
    while (code.empty()) {
      char numbered[8];
      std::snprintf(numbered, sizeof numbered, "S%04d", next++ % 10000);
      if (used.insert(numbered).second) code = numbered;
    }
  }
  return codes;
}

}  // namespace ldem::cli
