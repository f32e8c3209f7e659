// SPDX-License-Identifier: Apache-2.0
#include "render/error_json.hpp"

#include "common/json.hpp"

namespace ldem::cli {

std::string error_json(std::string_view code, std::string_view message, std::string_view reason,
                       const std::vector<FieldViolation>& violations) {
  return JsonObject()
      .boolean("ok", false)
      .string("code", code)
      .string("message", message)
      .string("reason", reason)
      .raw("violations",
           json_array(
               violations,
               [](const FieldViolation& v) {
                 return JsonObject().string("field", v.field).string("reason", v.reason).str();
               }))
      .str();
}

}  // namespace ldem::cli
