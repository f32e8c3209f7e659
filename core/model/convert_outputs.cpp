// SPDX-License-Identifier: Apache-2.0
// The scenario's outputs: energy and probe intervals, point and line probes,
// snapshot times.
#include "model/conversion.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "model/validate.hpp"

namespace ldem {
namespace {

void check_output_name(Conversion& c, const std::string& field, const std::string& name,
                       std::map<std::string, std::string>& seen) {
  if (!c.short_text(field, name, kMaxNameBytes)) return;
  if (name.empty()) {
    c.add(field, "must not be empty");
  } else if (!is_identifier(name, false)) {
    c.add(field, "must match [A-Za-z0-9_-]+, got " + quoted(name));
  } else if (const auto it = seen.find(name); it != seen.end()) {
    c.add(field, "duplicates " + it->second + " " + quoted(name) +
                     " (probe and line names must be unique)");
  } else {
    seen.emplace(name, field);
  }
}

}  // namespace

void convert_outputs(Conversion& c) {
  const v1::Outputs& o = c.s.outputs();
  OutputsModel& m = c.model.outputs;
  if (c.non_negative("outputs.energy_interval", o.energy_interval())) {
    m.energy_interval = o.energy_interval() > 0 ? o.energy_interval() : c.model.end_time / 1000;
  }
  if (!o.stations_file().empty()) {
    c.add("outputs.stations_file",
          "is read where the scenario file is (ldemctl adds its receivers to the probes before "
          "it sends the scenario); the daemon reads no files, got " +
              quoted(o.stations_file()));
  }
  c.non_negative("outputs.probe_interval", o.probe_interval());
  m.probe_interval = o.probe_interval();
  std::map<std::string, std::string> names;  // name -> field path of its first use
  // Counted before anything loops over them.
  if (o.probes_size() > kMaxProbes) {
    c.add("outputs.probes", "at most " + std::to_string(kMaxProbes) + " probes, got " +
                                std::to_string(o.probes_size()) + " (use a line probe for a row)");
    return;
  }
  if (o.lines_size() > kMaxLines) {
    c.add("outputs.lines",
          "at most " + std::to_string(kMaxLines) + " lines, got " + std::to_string(o.lines_size()));
    return;
  }
  std::uint64_t line_points = 0;
  for (const v1::LineProbe& l : o.lines()) line_points += l.count();
  if (line_points > kMaxTotalLinePoints) {
    c.add("outputs.lines", "at most " + std::to_string(kMaxTotalLinePoints) +
                               " points on all lines together, got " + std::to_string(line_points));
  }
  for (int i = 0; i < o.probes_size(); ++i) {
    const v1::PointProbe& p = o.probes(i);
    const std::string path = at("outputs.probes", i);
    check_output_name(c, path + ".name", p.name(), names);
    c.inside_domain(path + ".point", to_vec(p.point()));
    m.probes.push_back({p.name(), to_vec(p.point())});
  }
  for (int i = 0; i < o.lines_size(); ++i) {
    const v1::LineProbe& l = o.lines(i);
    const std::string path = at("outputs.lines", i);
    check_output_name(c, path + ".name", l.name(), names);
    c.inside_domain(path + ".start", to_vec(l.start()));
    c.inside_domain(path + ".end", to_vec(l.end()));
    if (l.count() < 2 || l.count() > kMaxLinePoints) {
      c.add(path + ".count", "must be in [2, " + std::to_string(kMaxLinePoints) + "], got " +
                                 std::to_string(l.count()));
    }
    m.lines.push_back({l.name(), to_vec(l.start()), to_vec(l.end()), l.count()});
  }
  if (o.snapshot_times_size() > kMaxSnapshots) {
    c.add("outputs.snapshot_times", "at most " + std::to_string(kMaxSnapshots) +
                                        " snapshots, got " +
                                        std::to_string(o.snapshot_times_size()));
  }
  for (int i = 0; i < o.snapshot_times_size(); ++i) {
    const double t = o.snapshot_times(i);
    const std::string path = at("outputs.snapshot_times", i);
    if (!std::isfinite(t) || !(t >= 0)) {
      c.add(path, "must be >= 0 and finite, got " + num(t));
    } else if (c.end_time_ok && t > c.model.end_time) {
      c.add(path, "must be within [0, end_time = " + num(c.model.end_time) + "], got " + num(t));
    }
  }
  m.snapshot_times.assign(o.snapshot_times().begin(), o.snapshot_times().end());
  std::sort(m.snapshot_times.begin(), m.snapshot_times.end());
  const auto last = std::unique(m.snapshot_times.begin(), m.snapshot_times.end());
  if (last != m.snapshot_times.end()) {
    c.warn("outputs.snapshot_times: " + std::to_string(m.snapshot_times.end() - last) +
           " repeated time(s) ignored");
    m.snapshot_times.erase(last, m.snapshot_times.end());
  }
}

}  // namespace ldem
