// SPDX-License-Identifier: Apache-2.0
// `ldemctl validate SCENARIO`: the validator's report without running.
#include <cstdio>

#include "commands/commands.hpp"
#include "commands/scenario_input.hpp"
#include "exit_codes.hpp"
#include "model/report.hpp"

namespace ldem::cli {
namespace {

struct ValidateOptions {
  std::string scenario;
};

void print_json_report(const Model& m) {
  const ModelReport& r = m.report;
  std::string warnings;
  for (std::size_t i = 0; i < r.warnings.size(); ++i) {
    warnings += (i ? ", " : "") + json_quote(r.warnings[i]);
  }
  std::printf(
      "{\"ok\": true, \"name\": %s, \"cells\": %llu, \"nodes\": %llu, \"bars\": %llu, "
      "\"memory_estimate_bytes\": %llu, \"dt\": %.9g, \"dt_limit\": %.9g, \"steps\": %llu, "
      "\"lambda_min\": %.9g, \"cells_per_wavelength\": %.9g, \"warnings\": [%s]}\n",
      json_quote(m.name).c_str(), static_cast<unsigned long long>(r.cells),
      static_cast<unsigned long long>(r.nodes), static_cast<unsigned long long>(r.bars),
      static_cast<unsigned long long>(r.memory_estimate_bytes), r.dt, r.dt_limit,
      static_cast<unsigned long long>(r.steps), r.lambda_min, r.cells_per_wavelength,
      warnings.c_str());
}

}  // namespace

void add_validate_command(CLI::App& app, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<ValidateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Check a scenario file and print what it derives, without running it");
  cmd->footer(
      "Example:\n  ldemctl validate examples/sim1.textproto\n  ldemctl --format json validate "
      "examples/sim1.textproto");
  cmd->add_option("scenario", options->scenario, "Scenario file (.textproto or .json)")->required();
  cmd->callback([options, &global, &exit_code] {
    const auto model = load_and_validate(options->scenario, global, exit_code);
    if (!model) return;
    if (global.format == "json") {
      print_json_report(*model);
    } else if (!global.quiet) {
      std::printf("%s: valid\n%s", options->scenario.c_str(), format_report(*model).c_str());
    }
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
