// SPDX-License-Identifier: Apache-2.0
// Scenario files: protobuf text format (.textproto) and protobuf's JSON mapping
// (SPEC 5). Parse errors become Status values naming the file, line and column.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "common/status.hpp"
#include "ldem/v1/scenario.pb.h"

namespace ldem {

enum class ScenarioFormat { TextProto, Json };

/// Parses a scenario from `text`. `source_name` (a file name, "<stdin>", ...)
/// prefixes every error. Unknown fields are errors in both formats.
///
/// Text format: a syntax error gives kInvalidArgument whose message is
/// `<source_name>:<line>:<column>: <what>` (1-based) for the first error, and
/// one FieldViolation per error the parser reported, with field
/// `<source_name>:<line>:<column>` and the parser's text as reason.
/// JSON: kInvalidArgument whose message is `<source_name>: <parser's text>`,
/// with one FieldViolation (field `<source_name>`); for a syntax error that
/// can be placed, `<source_name>: line L, column C: <what>` with field
/// `<source_name>:L:C` (1-based).
/// Only syntax and schema are checked here; validate() checks the values.
Result<v1::Scenario> parse_scenario(std::string_view text, ScenarioFormat format,
                                    std::string_view source_name);

/// The same for any message (a study): parse_scenario's syntax and schema
/// checks and errors, into `into`.
Status parse_message(std::string_view text, ScenarioFormat format, std::string_view source_name,
                     google::protobuf::Message& into);

/// The format a file name's extension selects: .textproto, .txtpb, .pbtxt and
/// .txt are text format, .json is JSON (case-insensitive); anything else is
/// kInvalidArgument naming the extension.
Result<ScenarioFormat> scenario_format_for(const std::filesystem::path& path);

/// Reads and parses a scenario file, the format from its extension
/// (scenario_format_for). A file that does not exist gives kNotFound, one that
/// cannot be read (a directory, no permission, an I/O error) kUnavailable;
/// both name the path; one longer than kMaxScenarioFileBytes (or a device
/// that never ends) kInvalidArgument, read no further than that. The
/// receivers of `outputs.stations_file` are added to its probes
/// (io/stations_file.hpp), so the scenario returned has none.
Result<v1::Scenario> load_scenario(const std::filesystem::path& path);

/// A scenario or study file's bytes, with load_scenario's errors for a
/// missing, unreadable or oversized file (no more than kMaxScenarioFileBytes
/// + one chunk is read).
Result<std::string> read_input_file(const std::filesystem::path& path);

/// The largest scenario file read: the daemon's default request limit.
inline constexpr std::size_t kMaxScenarioFileBytes = std::size_t{16} << 20;

/// The scenario in canonical protobuf text format (TextFormat::PrintToString):
/// parse_scenario(to_text(s), TextProto, ...) gives back `s`.
std::string to_text(const v1::Scenario& scenario);

/// The scenario in protobuf's JSON mapping, indented, with the proto field
/// names (snake_case, as in the text format); parse_scenario(..., Json, ...)
/// reads it back.
std::string to_json(const v1::Scenario& scenario);

}  // namespace ldem
