// SPDX-License-Identifier: Apache-2.0
#include "commands/scenario_input.hpp"

#include "exit_codes.hpp"
#include "io/scenario_file.hpp"
#include "model/validate.hpp"
#include "render/error_json.hpp"

namespace ldem::cli {

void print_status(const Status& status, const GlobalOptions& global) {
  if (global.format == "json") {
    std::printf("%s\n", error_json(status_code_name(status.code()), status.message(),
                                   status.reason(), status.violations())
                            .c_str());
    return;
  }
  std::fprintf(stderr, "error: %s\n", status.message().c_str());
  // A lone problem the message already states (a parse error) is not repeated.
  const auto& violations = status.violations();
  if (violations.size() == 1 && status.message().find(violations[0].reason) != std::string::npos) {
    return;
  }
  for (const FieldViolation& v : violations) {
    std::fprintf(stderr, "  %s: %s\n", v.field.c_str(), v.reason.c_str());
  }
}

std::optional<Model> load_and_validate(const std::filesystem::path& path,
                                       const GlobalOptions& global, int& exit_code) {
  auto scenario = load_scenario(path);
  if (!scenario.ok()) {
    print_status(scenario.status(), global);
    exit_code = exit_code_for(scenario.status());
    return std::nullopt;
  }
  auto model = validate(scenario.value());
  if (!model.ok()) {
    print_status(model.status(), global);
    exit_code = exit_code_for(model.status());
    return std::nullopt;
  }
  return std::move(model).value();
}

std::optional<PreparedModel> load_and_prepare(const std::filesystem::path& path,
                                              const GlobalOptions& global, int& exit_code) {
  auto model = load_and_validate(path, global, exit_code);
  if (!model) return std::nullopt;
  auto prepared = prepare(*model);
  if (!prepared.ok()) {
    print_status(prepared.status(), global);
    exit_code = exit_code_for(prepared.status());
    return std::nullopt;
  }
  return PreparedModel{*std::move(model), std::move(prepared).value()};
}

}  // namespace ldem::cli
