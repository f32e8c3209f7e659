// SPDX-License-Identifier: Apache-2.0
#include "common/json.hpp"

#include <cmath>
#include <cstdio>

namespace ldem {

std::string json_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 8);
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char code[8];
          std::snprintf(code, sizeof code, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
          out += code;
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string json_quote(std::string_view text) {
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "\"" + string.
  std::string out = "\"";
  out += json_escape(text);
  out += '"';
  return out;
}

std::string json_number(double value, const char* format) {
  if (!std::isfinite(value)) return "null";
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string json_number(const std::optional<double>& value) {
  return value ? json_number(*value) : std::string("null");
}

JsonObject& JsonObject::raw(std::string_view key, std::string_view json) {
  if (!members_.empty()) members_ += ", ";
  members_ += json_quote(key);
  members_ += ": ";
  members_ += json;
  return *this;
}

}  // namespace ldem
