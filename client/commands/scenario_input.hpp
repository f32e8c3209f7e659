// SPDX-License-Identifier: Apache-2.0
// Loading and validating a scenario file, with the problems printed for people
// or as JSON: shared by `run` and `validate`.
#pragma once

#include <cstdio>
#include <filesystem>
#include <optional>

#include "commands/commands.hpp"
#include "common/status.hpp"
#include "model/model.hpp"
#include "solver/prepare.hpp"

namespace ldem::cli {

/// The validated model, or nullopt after printing every problem to `err`
/// (JSON on stdout under `-o json`); `exit_code` is set on failure.
std::optional<Model> load_and_validate(const std::filesystem::path& path,
                                       const GlobalOptions& global, int& exit_code);

struct PreparedModel {
  Model model;
  Prepared prepared;
};

/// load_and_validate() and then prepare(): the model with its lattice and
/// time step, or nullopt after printing every problem as above.
std::optional<PreparedModel> load_and_prepare(const std::filesystem::path& path,
                                              const GlobalOptions& global, int& exit_code);

/// Prints a failed status for people, or as a JSON object on stdout.
void print_status(const Status& status, const GlobalOptions& global);

}  // namespace ldem::cli
