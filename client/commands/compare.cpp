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
#include <vector>

#include "analysis/obstacle_points.hpp"
#include "analysis/reduction_ratio.hpp"
#include "commands/commands.hpp"
#include "commands/scenario_input.hpp"
#include "common/atomic_file.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"
#include "io/compare_results.hpp"

namespace ldem::cli {
namespace {

struct CompareOptions {
  std::string baseline;
  std::string barrier;
  std::string line = "surface";
  double origin = 25.0;  // m: the paper's x' origin, (25.0, 0, 23.75)
  double lambda_min = 0;
  double window = kDefaultNormalisationWindow;
  std::string window_kind = "behind";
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

std::string window_text(const ReductionTable& table) {
  char text[64];
  std::snprintf(
      text, sizeof text,
      table.window == NormalisationWindow::kBehind ? "0 <= x' <= %.6g m" : "|x'| <= %.6g m",
      table.window_half_width);
  return text;
}

std::string table_csv(const ReductionTable& table) {
  std::string out =
      "point,x,x_prime,x_prime_over_lambda_min,peak_baseline,peak_barrier,r_uz,normalised,"
      "normalised_baseline,site\n";
  for (const ReductionRow& r : table.rows) {
    out += std::to_string(r.point) + "," + exact(r.x) + "," + exact(r.x_prime) + "," +
           exact(r.x_prime_over_lambda_min) + "," + exact(r.peak_baseline) + "," +
           exact(r.peak_barrier) + "," + exact(r.r_uz) + "," + exact(r.normalised) + "," +
           exact(r.normalised_baseline) + "," + point_site_name(r.site) + "\n";
  }
  return out;
}

std::string summary_json(const ReductionSummary& s) {
  return JsonObject()
      .integer("behind", s.behind)
      .integer("left_out", s.left_out)
      .integer("used", s.used)
      .number("min_r_uz", s.min_r_uz)
      .number("min_at_x_prime", s.min_at_x_prime)
      .number("max_r_uz", s.max_r_uz)
      .number("max_at_x_prime", s.max_at_x_prime)
      .number("mean_r_uz", s.mean_r_uz)
      .number("first_above_one_x_prime", s.first_above_one_x_prime)
      .str();
}

std::string summary_text(const ReductionTable& table) {
  const ReductionSummary& s = table.summary;
  char text[512];
  std::snprintf(text, sizeof text,
                "r_uz behind the barrier (x' >= 0): %zu points, %zu on or inside the obstacle "
                "left out, %zu used\n",
                s.behind, s.left_out, s.used);
  std::string out = text;
  if (s.used > 0) {
    std::snprintf(text, sizeof text,
                  "  min %.4f at x' = %.4g m, max %.4f at x' = %.4g m, mean %.4f; ", *s.min_r_uz,
                  *s.min_at_x_prime, *s.max_r_uz, *s.max_at_x_prime, *s.mean_r_uz);
    out += text;
    if (s.first_above_one_x_prime) {
      std::snprintf(text, sizeof text, "first above 1 at x' = %.4g m (x'/lambda_min = %.4g)\n",
                    *s.first_above_one_x_prime, *s.first_above_one_x_prime / table.lambda_min);
    } else {
      std::snprintf(text, sizeof text, "never above 1\n");
    }
    out += text;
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
                .number("normalised_baseline", r.normalised_baseline)
                .string("site", point_site_name(r.site))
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
             .string("window", normalisation_window_name(table.window))
             .number("window_peak_barrier", table.window_peak_barrier)
             .number("window_peak_baseline", table.window_peak_baseline)
             .raw("summary", summary_json(table.summary))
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
                "each run normalised by its own peak within %s: baseline %s m, barrier %s m\n",
                table.line.c_str(), table.rows.size(), table.origin_x, table.lambda_min,
                lambda_min_source.c_str(), window_text(table).c_str(),
                brief(table.window_peak_baseline, "%.4g").c_str(),
                brief(table.window_peak_barrier, "%.4g").c_str());
  out += line;
  std::snprintf(line, sizeof line, "%5s %10s %10s %10s %14s %14s %10s %10s %10s %6s\n", "point",
                "x (m)", "x' (m)", "x'/lmin", "peak base (m)", "peak bar. (m)", "r_uz",
                "norm. base", "norm. bar.", "site");
  out += line;
  for (const ReductionRow& r : table.rows) {
    std::snprintf(line, sizeof line, "%5zu %10.4g %10.4g %10.4g %14.5g %14.5g %10s %10s %10s %6s\n",
                  r.point, r.x, r.x_prime, r.x_prime_over_lambda_min, r.peak_baseline,
                  r.peak_barrier, brief(r.r_uz, "%.4f").c_str(),
                  brief(r.normalised_baseline, "%.4f").c_str(), brief(r.normalised, "%.4f").c_str(),
                  point_site_name(r.site));
    out += line;
  }
  return out + summary_text(table);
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

}  // namespace

void add_compare_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* cmd = app.add_subcommand(
      "compare", "Reduction ratio r_uz(x') of a barrier along a line probe of two runs (Eq. 20)");
  cmd->footer(
      "r_uz = max_t |u_z| with the barrier / max_t |u_z| without, per point; x' = x - ORIGIN.\n"
      "Example:\n  ldemctl compare results/sim2_baseline.h5 results/sim2_barrier.h5 --line surface "
      "--csv r_uz.csv\n  ldemctl -o json compare a.h5 b.h5 --origin 25 --window 5 --window-kind "
      "behind\n"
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
                  "Width W of the window that normalises each run's profile (m)")
      ->check(at_least_zero(false))
      ->capture_default_str();
  cmd->add_option("--window-kind", options->window_kind,
                  "behind: 0 <= x' <= W (the paper's Fig. 9b); around: |x'| <= W")
      ->check(CLI::IsMember({"behind", "around"}))
      ->capture_default_str();
  cmd->add_option("--csv", options->csv, "Write the table as CSV to FILE")->type_name("FILE");
  cmd->add_option("--json", options->json, "Write the table as JSON to FILE")->type_name("FILE");

  cmd->callback([options, lambda_option, &global, &exit_code] {
    const CompareOptions& o = *options;
    auto fail = [&](const Status& status) {
      print_status(status, global);
      exit_code = exit_code_for(status);
    };
    CompareRequest request;
    request.baseline = o.baseline;
    request.barrier = o.barrier;
    request.line = o.line;
    request.origin_x = o.origin;
    request.window_half_width = o.window;
    request.window =
        o.window_kind == "around" ? NormalisationWindow::kAround : NormalisationWindow::kBehind;
    std::string lambda_min_source = "the baseline's /model lambda_min";
    if (lambda_option->count() > 0) {
      request.lambda_min = o.lambda_min;
      lambda_min_source = "--lambda-min";
    }
    Result<ReductionTable> table = compare_results(request);
    if (!table.ok()) {
      return fail(table.status());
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
