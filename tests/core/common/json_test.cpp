// SPDX-License-Identifier: Apache-2.0
// common/json: escapes, numbers that round-trip, and objects in ldemctl's
// output style, against hand-written JSON text.
#include "common/json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace ldem {
namespace {

TEST(Json, StringsAreEscaped) {
  EXPECT_EQ(json_escape("plain"), "plain");
  EXPECT_EQ(json_quote("a \"quoted\" \\ path"), "\"a \\\"quoted\\\" \\\\ path\"");
  EXPECT_EQ(json_quote("two\nlines\r\ttab\x01\x1f"), "\"two\\nlines\\r\\ttab\\u0001\\u001f\"");
  EXPECT_EQ(json_quote("béton"), "\"béton\"");  // UTF-8 passes through
  EXPECT_EQ(json_quote(""), "\"\"");
}

TEST(Json, NumbersReadBackToTheSameBitsAndNonFiniteIsNull) {
  for (double v : {0.1, -1.0 / 3.0, 6.02214076e23, 5e-324, 1500.0}) {
    const std::string text = json_number(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
  EXPECT_EQ(json_number(1500.0), "1500");
  EXPECT_EQ(json_number(0.1), "0.10000000000000001");
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(json_number(-std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(std::optional<double>{}), "null");
  EXPECT_EQ(json_number(std::optional<double>{2.5}), "2.5");
  EXPECT_EQ(json_number(1.0 / 3.0, "%.6g"), "0.333333");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity(), "%.6g"), "null");
}

TEST(Json, ObjectsKeepTheirOrderAndStyle) {
  EXPECT_EQ(JsonObject().str(), "{}");
  const std::vector<std::string> notes{"a", "b\"c"};
  const std::string text =
      JsonObject()
          .boolean("ok", true)
          .string("file", "x.h5")
          .integer("points", 21)
          .number("dt", 0.5)
          .null("derived")
          .raw("notes", json_array(notes, [](const std::string& n) { return json_quote(n); }))
          .raw("empty", json_array(std::vector<int>{}, [](int i) { return std::to_string(i); }))
          .str();
  EXPECT_EQ(text,
            "{\"ok\": true, \"file\": \"x.h5\", \"points\": 21, \"dt\": 0.5, \"derived\": null, "
            "\"notes\": [\"a\", \"b\\\"c\"], \"empty\": []}");
}

}  // namespace
}  // namespace ldem
