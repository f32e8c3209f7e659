// SPDX-License-Identifier: Apache-2.0
#include "export/csv_file.hpp"

#include <cstdio>

namespace ldem::cli {
namespace {

std::string exact(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

}  // namespace

std::string csv_file(const std::vector<Trace>& traces, const std::string& source) {
  std::string out = "# ldem export of " + source + "\n";
  if (traces.empty()) return out + "time [s]\n";
  out += "# " + traces[0].quantity + " in " + traces[0].units + ", time in s\n";
  std::string header = "time [s]";
  for (const Trace& t : traces) {
    const std::string column = t.station + "." + "xyz"[t.axis];
    header += "," + column + " [" + t.units + "]";
    out += "# " + column + " at x = " + exact(t.position.x) + " m, y = " + exact(t.position.y) +
           " m, z = " + exact(t.position.z) + " m\n";
  }
  out += header + "\n";
  const std::vector<double>& first = traces[0].samples;
  for (std::size_t n = 0; n < first.size(); ++n) {
    out += exact(traces[0].times[n]);
    for (const Trace& t : traces) out += "," + exact(t.samples[n]);
    out += "\n";
  }
  return out;
}

}  // namespace ldem::cli
