// SPDX-License-Identifier: Apache-2.0
// ldemctl's JSON for a failure, local (a scenario that does not validate) or
// from the daemon: one shape for every command.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/status.hpp"

namespace ldem::cli {

/// {"ok": false, "code": ..., "message": ..., "reason": ..., "violations":
/// [{"field": ..., "reason": ...}, ...]}, without a trailing newline.
std::string error_json(std::string_view code, std::string_view message, std::string_view reason,
                       const std::vector<FieldViolation>& violations);

}  // namespace ldem::cli
