// SPDX-License-Identifier: Apache-2.0
// `ldemctl export RESULT.h5 --probe A --format sac`: a result's receiver
// histories as seismograms, in the formats seismologists and engineers read
// (CSV, SAC, miniSEED), each component of the chosen quantity a trace.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/scenario_input.hpp"
#include "common/atomic_file.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"
#include "export/csv_file.hpp"
#include "export/mseed_file.hpp"
#include "export/sac_file.hpp"
#include "export/seed_codes.hpp"
#include "export/trace.hpp"
#include "io/result_reader.hpp"

namespace ldem::cli {
namespace {

namespace fs = std::filesystem;

struct ExportOptions {
  std::string result;
  std::vector<std::string> probes, lines;
  bool all_probes = false;
  std::string quantity = "displacement";
  std::string component = "all";
  std::string format = "csv";
  std::string out;
  std::string network = "XX";  // SEED's network code for temporary and test data
};

using Rows = std::vector<std::array<double, 3>>;

const char* units_of(const std::string& quantity) {
  return quantity == "displacement" ? "m" : quantity == "velocity" ? "m/s" : "m/s^2";
}

std::vector<int> axes_of(const std::string& component) {
  if (component == "all") return {0, 1, 2};
  return {component == "x" ? 0 : component == "y" ? 1 : 2};
}

// The interval of evenly spaced times, 0 when they are not (a probe_interval
// that is no multiple of dt samples at the first step after each due time).
double even_interval(const std::vector<double>& times) {
  if (times.size() < 2) return 0;
  const double delta = (times.back() - times.front()) / double(times.size() - 1);
  for (std::size_t n = 1; n < times.size(); ++n) {
    if (std::abs(times[n] - times[n - 1] - delta) > 1e-6 * delta) return 0;
  }
  return delta;
}

// One trace per chosen axis of `rows` (`stride` rows per sample, this
// receiver's at `offset`).
void add_traces(std::vector<Trace>& traces, const ExportOptions& o, const std::string& station,
                const Vec3& position, const std::vector<double>& times, const Rows& rows,
                std::size_t stride, std::size_t offset) {
  for (const int axis : axes_of(o.component)) {
    Trace t;
    t.station = station;
    t.axis = axis;
    t.quantity = o.quantity;
    t.units = units_of(o.quantity);
    t.times = times;
    t.begin = times.empty() ? 0 : times.front();
    t.delta = even_interval(times);
    t.position = position;
    t.samples.reserve(times.size());
    for (std::size_t n = 0; n < times.size(); ++n)
      t.samples.push_back(rows[n * stride + offset][axis]);
    traces.push_back(std::move(t));
  }
}

Result<std::vector<Trace>> collect_traces(const ExportOptions& o) {
  std::vector<std::string> probes = o.probes;
  if (o.all_probes) {
    Result<std::vector<std::string>> names = record_names(o.result, "probes");
    if (!names.ok()) return names.status();
    probes.insert(probes.end(), names->begin(), names->end());
  }
  if (probes.empty() && o.lines.empty()) {
    return Status(StatusCode::kInvalidArgument,
                  "nothing to export: name --probe NAME, --line NAME or --all-probes");
  }
  std::vector<Trace> traces;
  for (const std::string& name : probes) {
    Result<ProbeRecord> p = read_probe(o.result, name);
    if (!p.ok()) return p.status();
    const Rows& rows = o.quantity == "displacement" ? p->displacement
                       : o.quantity == "velocity"   ? p->velocity
                                                    : p->acceleration;
    if (rows.size() != p->time.size()) {
      return Status(StatusCode::kFailedPrecondition,
                    "result file " + o.result + ": probe " + name +
                        " has no acceleration (the file was written before ldem recorded it); "
                        "export its velocity or displacement");
    }
    add_traces(traces, o, name, p->node.position, p->time, rows, 1, 0);
  }
  for (const std::string& name : o.lines) {
    if (o.quantity == "acceleration") {
      return Status(StatusCode::kInvalidArgument,
                    "--line " + name +
                        ": lines record displacement and velocity only; put a point probe where "
                        "the acceleration is wanted");
    }
    Result<LineRecord> l = read_line(o.result, name);
    if (!l.ok()) return l.status();
    const Rows& rows = o.quantity == "displacement" ? l->displacement : l->velocity;
    for (std::size_t k = 0; k < l->point_count(); ++k) {
      std::string index = std::to_string(k);
      index.insert(0, index.size() < 3 ? 3 - index.size() : 0, '0');
      add_traces(traces, o, name + "_" + index, l->nodes[k].position, l->time, rows,
                 l->point_count(), k);
    }
  }
  if (o.format != "csv") {
    for (const Trace& t : traces) {
      if (t.samples.size() < 2 || t.delta == 0) {
        return Status(StatusCode::kFailedPrecondition,
                      t.station + ": its " + std::to_string(t.samples.size()) +
                          " samples are not evenly spaced in time, which " + o.format +
                          " needs (a probe_interval that is not a multiple of dt samples at "
                          "uneven steps); record with probe_interval 0 or a multiple of dt, or "
                          "export --format csv");
      }
    }
  }
  return traces;
}

// The station code of each trace (at most `longest` characters): one per
// receiver, however many components it has.
std::vector<std::string> trace_station_codes(const std::vector<Trace>& traces,
                                             std::size_t longest) {
  std::vector<std::string> receivers;
  for (const Trace& t : traces) {
    if (receivers.empty() || receivers.back() != t.station) receivers.push_back(t.station);
  }
  const std::vector<std::string> codes = station_codes(receivers, longest);
  std::vector<std::string> per_trace;
  std::size_t r = 0;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    if (i > 0 && traces[i].station != traces[i - 1].station) ++r;
    per_trace.push_back(codes[r]);
  }
  return per_trace;
}

// The longest station code of a format: SEED's 5 characters, SAC's KSTNM 8.
std::size_t station_length(const std::string& format) { return format == "sac" ? 8 : 5; }

struct Written {
  fs::path path;
  std::size_t traces = 0;
};

// `codes`: each trace's station code (trace_station_codes).
Result<std::vector<Written>> write_traces(const ExportOptions& o, const std::vector<Trace>& traces,
                                          const std::vector<std::string>& codes) {
  const std::string stem = fs::path(o.result).stem().string() + "." + o.quantity;
  if (o.format == "csv") {
    const fs::path path = o.out.empty() ? fs::path(stem + ".csv") : fs::path(o.out);
    LDEM_RETURN_IF_ERROR(write_file_atomically(path, csv_file(traces, o.result)));
    return std::vector<Written>{{path, traces.size()}};
  }
  std::vector<SeedName> names;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    names.push_back({o.network, codes[i], "", channel_code(traces[i].delta, traces[i].axis)});
  }
  if (o.format == "mseed") {
    const fs::path path = o.out.empty() ? fs::path(stem + ".mseed") : fs::path(o.out);
    Result<std::string> bytes = mseed_file(traces, names);
    if (!bytes.ok()) return bytes.status();
    LDEM_RETURN_IF_ERROR(write_file_atomically(path, bytes.value()));
    return std::vector<Written>{{path, traces.size()}};
  }
  // SAC holds one trace a file: --out is their directory.
  const fs::path dir = o.out.empty() ? fs::path(".") : fs::path(o.out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return Status(StatusCode::kUnavailable, dir.string() + ": cannot create: " + ec.message());
  }
  std::vector<Written> written;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    const fs::path path =
        dir / (traces[i].station + "." + names[i].channel + "." + traces[i].quantity + ".sac");
    LDEM_RETURN_IF_ERROR(
        write_file_atomically(path, sac_file(traces[i], o.network, codes[i], names[i].channel)));
    written.push_back({path, 1});
  }
  return written;
}

}  // namespace

void add_export_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Receiver histories of a result file as CSV, SAC or miniSEED seismograms");
  cmd->footer(
      "One trace per receiver and component. SAC: one file per trace in --out DIR (default .),\n"
      "named STATION.CHANNEL.QUANTITY.sac; miniSEED and CSV: one file (--out FILE, default\n"
      "RESULT.QUANTITY.mseed / .csv). Channels are SEED codes: band from the sample rate,\n"
      "X (synthetic), E/N/Z for x/y/z; miniSEED station codes are the probe names where they\n"
      "are 1-5 letters and digits, else S0001, S0002, ... (the listing maps them).\n"
      "Examples:\n"
      "  ldemctl export results/sim1.h5 --probe A --quantity velocity --format sac --out sac/\n"
      "  ldemctl export results/sim1.h5 --all-probes --format mseed --out sim1.mseed\n"
      "  ldemctl export results/sim1.h5 --line surface --component z --format csv\n"
      "See docs/results.md.");
  cmd->add_option("result", options->result, "Result file (.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--probe", options->probes, "A point probe to export (repeatable)")
      ->type_name("NAME");
  cmd->add_option("--line", options->lines, "A line probe to export, every point (repeatable)")
      ->type_name("NAME");
  cmd->add_flag("--all-probes", options->all_probes, "Every point probe of the file");
  cmd->add_option("--quantity", options->quantity, "What to export")
      ->check(CLI::IsMember({"displacement", "velocity", "acceleration"}))
      ->capture_default_str();
  cmd->add_option("--component", options->component, "Which component")
      ->check(CLI::IsMember({"x", "y", "z", "all"}))
      ->capture_default_str();
  cmd->add_option("--format", options->format, "The file format")
      ->check(CLI::IsMember({"csv", "sac", "mseed"}))
      ->capture_default_str();
  cmd->add_option("--out", options->out, "The file (csv, mseed) or directory (sac) to write")
      ->type_name("PATH");
  cmd->add_option("--network", options->network, "SEED network code of the traces")
      ->capture_default_str();

  cmd->callback([options, &global, &exit_code] {
    const ExportOptions& o = *options;
    auto fail = [&](const Status& status) {
      print_status(status, global);
      exit_code = exit_code_for(status);
    };
    if (o.network.empty() || o.network.size() > 2) {
      return fail(
          Status(StatusCode::kInvalidArgument,
                 "--network: a SEED network code is 1-2 characters, got \"" + o.network + "\""));
    }
    Result<std::vector<Trace>> traces = collect_traces(o);
    if (!traces.ok()) return fail(traces.status());
    const std::vector<Trace>& all = traces.value();
    const std::vector<std::string> codes = trace_station_codes(all, station_length(o.format));
    Result<std::vector<Written>> written = write_traces(o, all, codes);
    if (!written.ok()) return fail(written.status());
    // Each receiver once, with its station code.
    std::vector<std::size_t> firsts;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (i == 0 || all[i].station != all[i - 1].station) firsts.push_back(i);
    }
    if (global.json()) {
      const std::string stations = json_array(firsts, [&](std::size_t i) {
        return JsonObject().string("receiver", all[i].station).string("station", codes[i]).str();
      });
      const std::string files = json_array(written.value(), [](const Written& w) {
        return JsonObject().string("path", w.path.string()).integer("traces", w.traces).str();
      });
      std::printf("%s\n", JsonObject()
                              .boolean("ok", true)
                              .string("format", o.format)
                              .string("quantity", o.quantity)
                              .integer("traces", all.size())
                              .raw("files", files)
                              .raw("stations", stations)
                              .str()
                              .c_str());
    } else if (!global.quiet) {
      for (const Written& w : written.value()) {
        std::printf("wrote %s (%zu trace%s)\n", w.path.string().c_str(), w.traces,
                    w.traces == 1 ? "" : "s");
      }
      if (o.format != "csv") {
        for (const std::size_t i : firsts) {
          if (codes[i] != all[i].station) {
            std::printf("  station %s = %s\n", codes[i].c_str(), all[i].station.c_str());
          }
        }
      }
    }
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
