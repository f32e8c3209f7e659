// SPDX-License-Identifier: Apache-2.0
// `ldemctl info RESULT.h5`: the run's facts, then the derived products stored
// under /derived (travel times against Eq. 14-16, v_P against direction, the
// f-k maxima), for people or as JSON (docs/derived.md).
#include "commands/info.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands/scenario_input.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"
#include "io/result_overview.hpp"

namespace ldem::cli {
namespace {

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string brief(const std::optional<double>& v, const char* pattern = "%.5f") {
  return v ? format(pattern, *v) : std::string("-");
}

std::string percent(const std::optional<double>& v) {
  return v ? format("%+.2f %%", 100 * *v) : std::string("-");
}

std::string json_peak(const FkPeak& p) {
  return JsonObject()
      .number("frequency", p.frequency)
      .number("wavenumber", p.wavenumber)
      .number("amplitude", p.amplitude)
      .str();
}

std::string json_strings(const std::vector<std::string>& items) {
  return json_array(items, [](const std::string& s) { return json_quote(s); });
}

std::string arrivals_text(const ArrivalSummary& a) {
  std::string out =
      "\nArrival times from " + a.source + " at (" + format("%.4g", a.source_point.x) + ", " +
      format("%.4g", a.source_point.y) + ", " + format("%.4g", a.source_point.z) +
      ") m, travel time = pick - the same rule's pick on the source function\n" +
      "  first motion (" + a.first_motion_phase + "): |u| reaches " +
      format("%.3g", 100 * a.first_motion_fraction) +
      " % of its first peak; group (R): envelope of u_z reaches " +
      format("%.3g", 100 * a.group_arrival_fraction) + " % of its maximum\n" + "  v_P " +
      format("%.2f", a.p_wave_speed) + ", v_S " + format("%.2f", a.s_wave_speed) + ", v_R " +
      format("%.2f", a.rayleigh_speed) + " m/s (Eq. 14-16)\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-10s %8s %7s %10s %10s %9s %10s %10s %9s\n", "probe",
                "dist (m)", "phi", "first (s)", ("theory " + a.first_motion_phase).c_str(), "error",
                "group (s)", "theory R", "error");
  out += line;
  for (const ProbeArrivals& p : a.probes) {
    const double theory = a.first_motion_phase == "S" ? p.theory_s : p.theory_p;
    std::snprintf(line, sizeof line, "  %-10s %8.3f %7.2f %10s %10.5f %9s %10s %10.5f %9s\n",
                  p.probe.c_str(), p.distance, p.phi_degrees, brief(p.first_motion).c_str(), theory,
                  percent(p.first_motion_error).c_str(), brief(p.group_arrival).c_str(), p.theory_r,
                  percent(p.group_arrival_error).c_str());
    out += line;
  }
  return out;
}

std::string direction_text(const DirectionAnalysis& d) {
  std::string out =
      "\nv_P against direction (probes " + d.prefix + "*): mean " + format("%.2f", d.mean_speed) +
      " m/s (Eq. 14: " + format("%.2f", d.theory_speed) + "), largest deviation from the mean " +
      format("%.2f", 100 * d.largest_deviation) + " %\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-10s %9s %10s %11s\n", "probe", "phi (deg)", "v_P (m/s)",
                "v_P / mean");
  out += line;
  for (const DirectionSample& s : d.samples) {
    std::snprintf(line, sizeof line, "  %-10s %9.2f %10.2f %11.4f\n", s.probe.c_str(),
                  s.phi_degrees, s.speed, s.normalised);
    out += line;
  }
  return out;
}

std::string fk_text(const FkMap& m) {
  auto peak = [](const char* what, const FkPeak& p) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "  %-14s %.4g m at f = %.4g Hz, k = %.4g 1/m (lambda %.4g m, f/k %.4g m/s)\n",
                  what, p.amplitude, p.frequency, p.wavenumber,
                  p.wavenumber != 0 ? 1 / std::abs(p.wavenumber) : INFINITY,
                  p.wavenumber != 0 ? p.frequency / p.wavenumber : INFINITY);
    return std::string(line);
  };
  char head[256];
  std::snprintf(head, sizeof head,
                "\nf-k map of line %s: %zu samples x %zu points (dt %.4g s, ds %.4g m), "
                "df %.4g Hz, dk %.4g 1/m\n",
                m.line.c_str(), m.samples, m.points, m.time_step, m.spacing, m.frequency_step,
                m.wavenumber_step);
  return head + peak("maximum", m.peak) + peak("on the P line", m.line_peaks[0]) +
         peak("on the S line", m.line_peaks[1]) + peak("on the R line", m.line_peaks[2]);
}

std::string overview_text(const std::string& path, const ResultOverview& o) {
  std::string out = "result file " + path + ": scenario " + o.scenario_name + " (ldem " +
                    o.software_version + ", " + o.created + ")\n";
  char line[256];
  std::snprintf(line, sizeof line,
                "  %.0f nodes, %.0f bars; %.0f steps of %.4g s to %.4g s in %.3g s on %.0f "
                "threads; max energy residual %.2e\n",
                o.nodes, o.bars, o.steps, o.dt, o.end_time, o.wall_seconds, o.threads,
                o.max_relative_residual);
  out += line;
  out += "  probes (" + std::to_string(o.probes.size()) + "):";
  for (const std::string& p : o.probes) {
    out += " " + p;
  }
  out += "\n  lines:";
  for (const LineOverview& l : o.lines) {
    out += " " + l.name + " (" + std::to_string(l.points) + " points)";
  }
  out += "\n  snapshots (" + std::to_string(o.snapshot_times.size()) + "):";
  for (double t : o.snapshot_times) {
    out += " " + format("%.4g", t);
  }
  out += o.snapshot_times.empty() ? "\n" : " s\n";
  out += std::string("  damage: ") + (o.has_damage ? "recorded (/damage)" : "none") + "\n";
  if (!o.derived) {
    return out + "  derived products: " + o.derived_missing + "\n";
  }
  const DerivedProducts& d = *o.derived;
  if (d.arrivals) {
    out += arrivals_text(*d.arrivals);
  }
  if (d.direction) {
    out += direction_text(*d.direction);
  }
  for (const FkMap& m : d.fk_maps) {
    out += fk_text(m);
  }
  for (const std::string& note : d.notes) {
    out += "\nnote: " + note + "\n";
  }
  return out;
}

std::string arrivals_json(const ArrivalSummary& a) {
  const std::string probes = json_array(a.probes, [](const ProbeArrivals& p) {
    return JsonObject()
        .string("probe", p.probe)
        .number("distance", p.distance)
        .number("phi", p.phi_degrees)
        .number("first_motion", p.first_motion)
        .number("first_motion_error", p.first_motion_error)
        .number("group_arrival", p.group_arrival)
        .number("group_arrival_error", p.group_arrival_error)
        .number("theory_p", p.theory_p)
        .number("theory_s", p.theory_s)
        .number("theory_r", p.theory_r)
        .str();
  });
  return JsonObject()
      .string("source", a.source)
      .string("first_motion_phase", a.first_motion_phase)
      .number("p_wave_speed", a.p_wave_speed)
      .number("s_wave_speed", a.s_wave_speed)
      .number("rayleigh_speed", a.rayleigh_speed)
      .raw("probes", probes)
      .str();
}

std::string direction_json(const DirectionAnalysis& d) {
  const std::string samples = json_array(d.samples, [](const DirectionSample& s) {
    return JsonObject()
        .string("probe", s.probe)
        .number("phi", s.phi_degrees)
        .number("speed", s.speed)
        .number("normalised", s.normalised)
        .str();
  });
  return JsonObject()
      .string("prefix", d.prefix)
      .number("mean_speed", d.mean_speed)
      .number("theory_speed", d.theory_speed)
      .number("largest_deviation", d.largest_deviation)
      .raw("samples", samples)
      .str();
}

std::string fk_json(const FkMap& m) {
  return JsonObject()
      .string("line", m.line)
      .number("frequency_step", m.frequency_step)
      .number("wavenumber_step", m.wavenumber_step)
      .raw("peak", json_peak(m.peak))
      .raw("peak_p", json_peak(m.line_peaks[0]))
      .raw("peak_s", json_peak(m.line_peaks[1]))
      .raw("peak_r", json_peak(m.line_peaks[2]))
      .str();
}

std::string overview_json(const std::string& path, const ResultOverview& o) {
  JsonObject out;
  out.boolean("ok", true)
      .string("file", path)
      .string("scenario", o.scenario_name)
      .string("software_version", o.software_version)
      .string("created", o.created)
      .number("nodes", o.nodes)
      .number("bars", o.bars)
      .number("steps", o.steps)
      .number("dt", o.dt)
      .number("end_time", o.end_time)
      .number("wall_seconds", o.wall_seconds)
      .number("max_relative_residual", o.max_relative_residual)
      .raw("probes", json_strings(o.probes))
      .raw("lines", json_array(o.lines,
                               [](const LineOverview& l) {
                                 return JsonObject()
                                     .string("name", l.name)
                                     .raw("points", std::to_string(l.points))
                                     .str();
                               }))
      .raw("snapshot_times", json_array(o.snapshot_times, [](double t) { return json_number(t); }))
      .boolean("damage", o.has_damage);
  if (!o.derived) {
    return out.null("derived").string("derived_missing", o.derived_missing).str() + "\n";
  }
  const DerivedProducts& d = *o.derived;
  const std::string derived =
      JsonObject()
          .raw("arrivals", d.arrivals ? arrivals_json(*d.arrivals) : "null")
          .raw("direction", d.direction ? direction_json(*d.direction) : "null")
          .raw("fk", json_array(d.fk_maps, fk_json))
          .raw("notes", json_strings(d.notes))
          .str();
  return out.raw("derived", derived).str() + "\n";
}

}  // namespace

void add_info_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "info", "What a result file holds, with its derived products (arrival times, v_P, f-k)");
  cmd->footer(
      "Example:\n  ldemctl info results/sim1.h5\n  ldemctl --format json info results/sim1.h5\n"
      "See docs/derived.md.");
  cmd->add_option("result", *path, "Result file (.h5)")->required();
  cmd->callback([path, &global, &exit_code] {
    Result<ResultOverview> overview = read_result_overview(*path);
    if (!overview.ok()) {
      print_status(overview.status(), global);
      exit_code = exit_code_for(overview.status());
      return;
    }
    const std::string text = global.format == "json" ? overview_json(*path, overview.value())
                                                     : overview_text(*path, overview.value());
    std::printf("%s", text.c_str());
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
