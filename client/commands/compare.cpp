// SPDX-License-Identifier: Apache-2.0
// `ldemctl compare BASELINE.h5 BARRIER.h5 --line surface`: the reduction ratio
// r_uz(x') of Eq. 20 along a line probe of two runs (docs/compare.md).

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "analysis/reduction_ratio.hpp"
#include "commands/commands.hpp"
#include "commands/scenario_input.hpp"
#include "common/atomic_file.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"
#include "io/result_reader.hpp"

namespace ldem::cli {
namespace {

namespace fs = std::filesystem;

struct CompareOptions {
  std::string baseline;
  std::string barrier;
  std::string line = "surface";
  double origin = 25.0;  // m: the paper's x' origin, (25.0, 0, 23.75)
  double lambda_min = 0;
  double window = kDefaultNormalisationWindow;
  std::string csv;
  std::string json;
};

/// A number with every digit, so that a file round-trips; empty when none.
std::string exact(std::optional<double> value) {
  if (!value || !std::isfinite(*value)) {
    return {};
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", *value);
  return text;
}

std::string brief(std::optional<double> value, const char* format = "%.6g") {
  if (!value) {
    return "-";
  }
  char text[32];
  std::snprintf(text, sizeof text, format, *value);
  return text;
}

std::string table_csv(const ReductionTable& table) {
  std::string out =
      "point,x,x_prime,x_prime_over_lambda_min,peak_baseline,peak_barrier,r_uz,normalised\n";
  for (const ReductionRow& r : table.rows) {
    out += std::to_string(r.point) + "," + exact(r.x) + "," + exact(r.x_prime) + "," +
           exact(r.x_prime_over_lambda_min) + "," + exact(r.peak_baseline) + "," +
           exact(r.peak_barrier) + "," + exact(r.r_uz) + "," + exact(r.normalised) + "\n";
  }
  return out;
}

std::string table_json(const CompareOptions& o, const ReductionTable& table,
                       const std::string& lambda_min_source) {
  // One row a line, for people who read the file.
  std::string rows;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const ReductionRow& r = table.rows[i];
    rows += (i ? ",\n    " : "\n    ") +
            JsonObject()
                .integer("point", r.point)
                .number("x", r.x)
                .number("x_prime", r.x_prime)
                .number("x_prime_over_lambda_min", r.x_prime_over_lambda_min)
                .number("peak_baseline", r.peak_baseline)
                .number("peak_barrier", r.peak_barrier)
                .number("r_uz", r.r_uz)
                .number("normalised", r.normalised)
                .str();
  }
  return JsonObject()
             .boolean("ok", true)
             .string("baseline", o.baseline)
             .string("barrier", o.barrier)
             .string("line", table.line)
             .integer("points", table.rows.size())
             .number("origin_x", table.origin_x)
             .number("lambda_min", table.lambda_min)
             .string("lambda_min_source", lambda_min_source)
             .number("window_half_width", table.window_half_width)
             .number("window_peak_barrier", table.window_peak_barrier)
             .number("baseline_duration", table.baseline_duration)
             .number("barrier_duration", table.barrier_duration)
             .raw("warnings", json_array(table.warnings, json_quote))
             .raw("rows", "[" + rows + (rows.empty() ? "]" : "\n  ]"))
             .str() +
         "\n";
}

std::string table_text(const CompareOptions& o, const ReductionTable& table,
                       const std::string& lambda_min_source) {
  std::string out = "baseline: " + o.baseline + "\nbarrier:  " + o.barrier + "\n";
  char line[256];
  std::snprintf(line, sizeof line,
                "line %s, %zu points; x' = x - %.6g m; lambda_min = %.6g m (%s)\n"
                "normalised by the barrier's peak %s m within |x'| <= %.6g m\n",
                table.line.c_str(), table.rows.size(), table.origin_x, table.lambda_min,
                lambda_min_source.c_str(), brief(table.window_peak_barrier, "%.4g").c_str(),
                table.window_half_width);
  out += line;
  std::snprintf(line, sizeof line, "%5s %10s %10s %10s %14s %14s %10s %10s\n", "point", "x (m)",
                "x' (m)", "x'/lmin", "peak base (m)", "peak bar. (m)", "r_uz", "normalised");
  out += line;
  for (const ReductionRow& r : table.rows) {
    std::snprintf(line, sizeof line, "%5zu %10.4g %10.4g %10.4g %14.5g %14.5g %10s %10s\n", r.point,
                  r.x, r.x_prime, r.x_prime_over_lambda_min, r.peak_baseline, r.peak_barrier,
                  brief(r.r_uz, "%.4f").c_str(), brief(r.normalised, "%.4f").c_str());
    out += line;
  }
  return out;
}

/// A number option's check with a readable message (CLI11's own prints the
/// range up to DBL_MAX): `strict` for > 0, otherwise >= 0.
CLI::Validator at_least_zero(bool strict) {
  return CLI::Validator(
      [strict](std::string& text) -> std::string {
        double value = 0;
        try {
          std::size_t used = 0;
          value = std::stod(text, &used);
          if (used != text.size()) {
            return "not a number: " + text;
          }
        } catch (const std::exception&) {
          return "not a number: " + text;
        }
        if (!std::isfinite(value) || (strict ? !(value > 0) : !(value >= 0))) {
          return std::string(strict ? "must be > 0" : "must be >= 0") + ", got " + text;
        }
        return {};
      },
      strict ? "POSITIVE" : "NONNEGATIVE");
}

/// Prefixes a failed status with what was being compared.
Status comparing(const CompareOptions& o, const Status& status) {
  return Status(status.code(),
                "cannot compare " + o.baseline + " (baseline) with " + o.barrier +
                    " (barrier) along line " + o.line + ": " + status.message(),
                status.reason(), status.violations());
}

}  // namespace

void add_compare_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Reduction ratio r_uz(x') of a barrier along a line probe of two runs (Eq. 20)");
  cmd->footer(
      "r_uz = max_t |u_z| with the barrier / max_t |u_z| without, per point; x' = x - ORIGIN.\n"
      "Example:\n  ldemctl compare results/sim2_baseline.h5 results/sim2_barrier.h5 --line surface "
      "--csv r_uz.csv\n  ldemctl --format json compare a.h5 b.h5 --origin 25 --window 5\n"
      "See docs/compare.md.");
  cmd->add_option("baseline", options->baseline, "Result file of the run without the barrier")
      ->required();
  cmd->add_option("barrier", options->barrier, "Result file of the run with the barrier")
      ->required();
  cmd->add_option("--line", options->line, "Line probe to compare")->capture_default_str();
  cmd->add_option("--origin", options->origin, "x of the x' origin (m)")->capture_default_str();
  CLI::Option* lambda_option =
      cmd->add_option("--lambda-min", options->lambda_min,
                      "lambda_min for x'/lambda_min (m; default: the baseline's /model lambda_min)")
          ->check(at_least_zero(true));
  cmd->add_option("--window", options->window,
                  "Half width of the window |x'| <= W that normalises the barrier's profile (m)")
      ->check(at_least_zero(false))
      ->capture_default_str();
  cmd->add_option("--csv", options->csv, "Write the table as CSV to FILE")->type_name("FILE");
  cmd->add_option("--json", options->json, "Write the table as JSON to FILE")->type_name("FILE");

  cmd->callback([options, lambda_option, &global, &exit_code] {
    const CompareOptions& o = *options;
    auto fail = [&](const Status& status) {
      print_status(status, global);
      exit_code = exit_code_for(status);
    };
    Result<LineRecord> baseline = read_line(o.baseline, o.line);
    if (!baseline.ok()) {
      return fail(baseline.status());
    }
    Result<LineRecord> barrier = read_line(o.barrier, o.line);
    if (!barrier.ok()) {
      return fail(barrier.status());
    }
    double lambda_min = o.lambda_min;
    std::string lambda_min_source = "--lambda-min";
    if (lambda_option->count() == 0) {
      Result<double> from_file = read_model_attribute(o.baseline, "lambda_min");
      if (!from_file.ok()) {
        return fail(from_file.status());
      }
      lambda_min = from_file.value();
      lambda_min_source = "the baseline's /model lambda_min";
    }
    Result<ReductionTable> table =
        reduction_ratio(baseline.value(), barrier.value(), o.origin, lambda_min, o.window);
    if (!table.ok()) {
      return fail(comparing(o, table.status()));
    }
    const std::string json = table_json(o, table.value(), lambda_min_source);
    if (!o.csv.empty()) {
      if (Status s = write_file_atomically(o.csv, table_csv(table.value())); !s.ok()) {
        return fail(s);
      }
    }
    if (!o.json.empty()) {
      if (Status s = write_file_atomically(o.json, json); !s.ok()) {
        return fail(s);
      }
    }
    if (global.format == "json") {
      std::printf("%s", json.c_str());
    } else {
      // Under -q a table written to a file is all that was asked for.
      if (!global.quiet || (o.csv.empty() && o.json.empty())) {
        std::printf("%s", table_text(o, table.value(), lambda_min_source).c_str());
      }
      if (!global.quiet) {
        for (const std::string& warning : table->warnings) {
          std::fprintf(stderr, "warning: %s\n", warning.c_str());
        }
      }
    }
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
