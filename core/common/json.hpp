// SPDX-License-Identifier: Apache-2.0
// Writing JSON text: the one string escape (ldemctl's `-o json` output, the
// daemon's JSON log lines) and a small object builder in ldemctl's output
// style, {"key": value, "key": value}, so that no front end builds JSON by
// concatenating quotes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ldem {

/// `text` with '"', '\\' and control characters escaped for a JSON string
/// (\n, \r, \t by name, the others as \u00XX); no quotes added.
std::string json_escape(std::string_view text);
/// `text` as a JSON string literal, quotes included.
std::string json_quote(std::string_view text);
/// A double in `format` (a printf format for one double; the default, %.17g,
/// reads back to the same bits); null when not finite.
std::string json_number(double value, const char* format = "%.17g");
/// json_number, or null for none.
std::string json_number(const std::optional<double>& value);

/// `[a, b, c]` of `item(x)` (each already JSON) for every x of `items`.
template <typename T, typename F>
std::string json_array(const std::vector<T>& items, F item) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i ? ", " : "");
    out += item(items[i]);
  }
  return out + "]";
}

/// One JSON object, members in the order added.
class JsonObject {
 public:
  /// A member whose value is already JSON text (an object, array, or a
  /// number formatted by the caller).
  JsonObject& raw(std::string_view key, std::string_view json);
  JsonObject& string(std::string_view key, std::string_view text) {
    return raw(key, json_quote(text));
  }
  JsonObject& number(std::string_view key, double value, const char* format = "%.17g") {
    return raw(key, json_number(value, format));
  }
  JsonObject& number(std::string_view key, const std::optional<double>& value) {
    return raw(key, json_number(value));
  }
  JsonObject& integer(std::string_view key, std::uint64_t value) {
    return raw(key, std::to_string(value));
  }
  JsonObject& boolean(std::string_view key, bool value) {
    return raw(key, value ? "true" : "false");
  }
  JsonObject& null(std::string_view key) { return raw(key, "null"); }

  /// `{"key": value, ...}`, `{}` without members.
  std::string str() const { return "{" + members_ + "}"; }

 private:
  std::string members_;
};

}  // namespace ldem
