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

std::string json_number(double v) {
  return std::isfinite(v) ? format("%.17g", v) : std::string("null");
}

std::string json_number(const std::optional<double>& v) {
  return v ? json_number(*v) : std::string("null");
}

std::string json_peak(const FkPeak& p) {
  return "{\"frequency\": " + json_number(p.frequency) +
         ", \"wavenumber\": " + json_number(p.wavenumber) +
         ", \"amplitude\": " + json_number(p.amplitude) + "}";
}

template <typename T, typename F>
std::string json_list(const std::vector<T>& items, F item) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i ? ", " : "") + item(items[i]);
  }
  return out + "]";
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

std::string overview_json(const std::string& path, const ResultOverview& o) {
  std::string out =
      "{\"ok\": true, \"file\": " + json_quote(path) +
      ", \"scenario\": " + json_quote(o.scenario_name) +
      ", \"software_version\": " + json_quote(o.software_version) +
      ", \"created\": " + json_quote(o.created) + ", \"nodes\": " + json_number(o.nodes) +
      ", \"bars\": " + json_number(o.bars) + ", \"steps\": " + json_number(o.steps) +
      ", \"dt\": " + json_number(o.dt) + ", \"end_time\": " + json_number(o.end_time) +
      ", \"wall_seconds\": " + json_number(o.wall_seconds) +
      ", \"max_relative_residual\": " + json_number(o.max_relative_residual) +
      ", \"probes\": " + json_list(o.probes, [](const std::string& p) { return json_quote(p); }) +
      ", \"lines\": " +
      json_list(o.lines,
                [](const LineOverview& l) {
                  return "{\"name\": " + json_quote(l.name) +
                         ", \"points\": " + std::to_string(l.points) + "}";
                }) +
      ", \"snapshot_times\": " +
      json_list(o.snapshot_times, [](double t) { return json_number(t); }) +
      ", \"damage\": " + (o.has_damage ? "true" : "false") + ", \"derived\": ";
  if (!o.derived) {
    return out + "null, \"derived_missing\": " + json_quote(o.derived_missing) + "}\n";
  }
  const DerivedProducts& d = *o.derived;
  std::string arrivals = "null";
  if (d.arrivals) {
    const ArrivalSummary& a = *d.arrivals;
    arrivals =
        "{\"source\": " + json_quote(a.source) +
        ", \"first_motion_phase\": " + json_quote(a.first_motion_phase) +
        ", \"p_wave_speed\": " + json_number(a.p_wave_speed) +
        ", \"s_wave_speed\": " + json_number(a.s_wave_speed) +
        ", \"rayleigh_speed\": " + json_number(a.rayleigh_speed) + ", \"probes\": " +
        json_list(a.probes,
                  [](const ProbeArrivals& p) {
                    return "{\"probe\": " + json_quote(p.probe) +
                           ", \"distance\": " + json_number(p.distance) +
                           ", \"phi\": " + json_number(p.phi_degrees) +
                           ", \"first_motion\": " + json_number(p.first_motion) +
                           ", \"first_motion_error\": " + json_number(p.first_motion_error) +
                           ", \"group_arrival\": " + json_number(p.group_arrival) +
                           ", \"group_arrival_error\": " + json_number(p.group_arrival_error) +
                           ", \"theory_p\": " + json_number(p.theory_p) +
                           ", \"theory_s\": " + json_number(p.theory_s) +
                           ", \"theory_r\": " + json_number(p.theory_r) + "}";
                  }) +
        "}";
  }
  std::string direction = "null";
  if (d.direction) {
    direction = "{\"prefix\": " + json_quote(d.direction->prefix) +
                ", \"mean_speed\": " + json_number(d.direction->mean_speed) +
                ", \"theory_speed\": " + json_number(d.direction->theory_speed) +
                ", \"largest_deviation\": " + json_number(d.direction->largest_deviation) +
                ", \"samples\": " +
                json_list(d.direction->samples,
                          [](const DirectionSample& s) {
                            return "{\"probe\": " + json_quote(s.probe) +
                                   ", \"phi\": " + json_number(s.phi_degrees) +
                                   ", \"speed\": " + json_number(s.speed) +
                                   ", \"normalised\": " + json_number(s.normalised) + "}";
                          }) +
                "}";
  }
  const std::string fk = json_list(d.fk_maps, [](const FkMap& m) {
    return "{\"line\": " + json_quote(m.line) +
           ", \"frequency_step\": " + json_number(m.frequency_step) +
           ", \"wavenumber_step\": " + json_number(m.wavenumber_step) +
           ", \"peak\": " + json_peak(m.peak) + ", \"peak_p\": " + json_peak(m.line_peaks[0]) +
           ", \"peak_s\": " + json_peak(m.line_peaks[1]) +
           ", \"peak_r\": " + json_peak(m.line_peaks[2]) + "}";
  });
  return out + "{\"arrivals\": " + arrivals + ", \"direction\": " + direction + ", \"fk\": " + fk +
         ", \"notes\": " + json_list(d.notes, [](const std::string& n) { return json_quote(n); }) +
         "}}\n";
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
