// SPDX-License-Identifier: Apache-2.0
// `ldemctl info RESULT.h5`: what a result file holds and its derived products.
#pragma once

#include "commands/commands.hpp"

namespace ldem::cli {

void add_info_command(CLI::App& app, const GlobalOptions& global, int& exit_code);

}  // namespace ldem::cli
