// SPDX-License-Identifier: Apache-2.0
// Scenario file reading: protobuf's parse errors are turned into Status values
// at once (STYLE 2.5), so nothing protobuf-specific leaves this file.
#include "io/scenario_file.hpp"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "common/nearest_name.hpp"
#include "io/stations_file.hpp"

namespace ldem {
namespace {

// What to write instead of an unknown field `name` of `message`: the nearest
// of its fields (proto or JSON spelling, whichever is nearer) if it looks
// like a slip, else the list of them.
std::string unknown_field_hint(const google::protobuf::Descriptor& message,
                               const std::string& name) {
  std::vector<std::string> names;
  std::string listed;
  for (int i = 0; i < message.field_count(); ++i) {
    const google::protobuf::FieldDescriptor& f = *message.field(i);
    names.push_back(f.name());
    if (f.json_name() != f.name()) names.push_back(f.json_name());
    listed += (i > 0 ? ", " : "") + f.name();
  }
  if (const auto nearest = nearest_name(name, names)) return "; did you mean \"" + *nearest + "\"?";
  return "; " + message.name() + "'s fields are " + listed;
}

// The text parser's unknown-field error with a hint appended; any other
// error unchanged.
std::string with_text_field_hint(const std::string& error) {
  static const std::regex unknown(R"re(Message type "([^"]+)" has no field named "([^"]+)")re");
  std::smatch m;
  if (!std::regex_search(error, m, unknown)) return error;
  const google::protobuf::Descriptor* message =
      google::protobuf::DescriptorPool::generated_pool()->FindMessageTypeByName(m[1].str());
  return message == nullptr ? error : error + unknown_field_hint(*message, m[2].str());
}

// The message at a JSON error's path ("regions[0].box") from `root`, by proto
// or JSON field names; nullptr when the path does not lead to one.
const google::protobuf::Descriptor* message_at(const google::protobuf::Descriptor* root,
                                               std::string_view path) {
  const google::protobuf::Descriptor* message = root;
  std::size_t begin = 0;
  while (message != nullptr && begin < path.size()) {
    std::size_t end = path.find('.', begin);
    if (end == std::string_view::npos) end = path.size();
    std::string segment(path.substr(begin, end - begin));
    segment = segment.substr(0, segment.find('['));
    const google::protobuf::FieldDescriptor* f = message->FindFieldByName(segment);
    if (f == nullptr) f = message->FindFieldByCamelcaseName(segment);
    message = f == nullptr ? nullptr : f->message_type();
    begin = end + 1;
  }
  return message;
}

// The JSON parser's unknown-field error ("(regions[0]) name: Cannot find
// field.") with a hint appended; any other error unchanged.
std::string with_json_field_hint(const google::protobuf::Descriptor* root,
                                 const std::string& error) {
  static const std::regex unknown(R"re(^(?:\(([^)]*)\) )?([^ :]+): Cannot find field\.)re");
  std::smatch m;
  if (!std::regex_search(error, m, unknown)) return error;
  const google::protobuf::Descriptor* message = message_at(root, m[1].str());
  return message == nullptr ? error : error + unknown_field_hint(*message, m[2].str());
}

// Collects every error the text-format parser reports; protobuf's line and
// column are 0-based, ours 1-based.
class CollectingErrorCollector final : public google::protobuf::io::ErrorCollector {
 public:
  explicit CollectingErrorCollector(std::string_view source_name) : source_name_(source_name) {}

  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    violations_.push_back(
        {source_name_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1),
         with_text_field_hint(message)});
  }

  std::vector<FieldViolation>& violations() { return violations_; }

 private:
  std::string source_name_;
  std::vector<FieldViolation> violations_;
};

Status parse_error(std::vector<FieldViolation> violations) {
  std::string message = violations.front().field + ": " + violations.front().reason;
  if (violations.size() > 1) {
    message += " (and " + std::to_string(violations.size() - 1) + " more)";
  }
  return {StatusCode::kInvalidArgument, std::move(message), "SCENARIO_PARSE_ERROR",
          std::move(violations)};
}

Status parse_text(std::string_view text, std::string_view source_name,
                  google::protobuf::Message& into) {
  CollectingErrorCollector errors(source_name);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  parser.AllowUnknownField(false);
  parser.AllowUnknownExtension(false);
  const bool ok = parser.ParseFromString(std::string(text), &into);
  if (!ok || !errors.violations().empty()) {
    if (errors.violations().empty()) {
      errors.violations().push_back({std::string(source_name), "could not parse the file"});
    }
    return parse_error(std::move(errors.violations()));
  }
  return {};
}

// Protobuf's JSON parser gives no position, only the text around the error
// with a caret under it ("what\n<context>\n    ^"): finding that context in
// the text gives the 1-based line and column; nullopt when it is not unique.
std::optional<std::pair<std::size_t, std::size_t>> json_error_position(std::string_view text,
                                                                       std::string_view what) {
  const std::size_t first = what.find('\n');
  const std::size_t caret_line = what.rfind('\n');
  const std::size_t caret = what.find('^', caret_line);
  if (first == std::string_view::npos || caret_line <= first || caret == std::string_view::npos) {
    return std::nullopt;
  }
  const std::string_view context = what.substr(first + 1, caret_line - first - 1);
  const std::size_t at = text.find(context);
  if (context.empty() || at == std::string_view::npos ||
      text.find(context, at + 1) != std::string_view::npos) {
    return std::nullopt;
  }
  const std::size_t offset = at + (caret - caret_line - 1);
  if (offset > text.size()) {
    return std::nullopt;
  }
  const std::string_view before = text.substr(0, offset);
  const std::size_t newline = before.rfind('\n');
  const std::size_t line = 1 + std::count(before.begin(), before.end(), '\n');
  return std::make_pair(line, newline == std::string_view::npos ? offset + 1 : offset - newline);
}

Status parse_json(std::string_view text, std::string_view source_name,
                  google::protobuf::Message& into) {
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(text.data(), text.size()), &into, options);
  if (!status.ok()) {
    std::string what(status.message().data(), status.message().size());
    while (!what.empty() && std::isspace(static_cast<unsigned char>(what.back()))) {
      what.pop_back();
    }
    if (what.empty()) {
      what = "could not parse the file";
    }
    const auto position = json_error_position(text, what);
    // The parser's context lines are of no use once the place is known or lost.
    what = with_json_field_hint(into.GetDescriptor(), what.substr(0, what.find('\n')));
    if (position) {
      const std::string line = std::to_string(position->first);
      const std::string column = std::to_string(position->second);
      const std::string message =
          std::string(source_name) + ": line " + line + ", column " + column + ": " + what;
      return Status(StatusCode::kInvalidArgument, message, "SCENARIO_PARSE_ERROR",
                    {{std::string(source_name) + ":" + line + ":" + column, std::move(what)}});
    }
    return parse_error({{std::string(source_name), std::move(what)}});
  }
  return {};
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

Status parse_message(std::string_view text, ScenarioFormat format, std::string_view source_name,
                     google::protobuf::Message& into) {
  switch (format) {
    case ScenarioFormat::TextProto:
      return parse_text(text, source_name, into);
    case ScenarioFormat::Json:
      return parse_json(text, source_name, into);
  }
  return Status(StatusCode::kInternal, "unknown scenario format");
}

Result<v1::Scenario> parse_scenario(std::string_view text, ScenarioFormat format,
                                    std::string_view source_name) {
  v1::Scenario scenario;
  LDEM_RETURN_IF_ERROR(parse_message(text, format, source_name, scenario));
  return scenario;
}

Result<ScenarioFormat> scenario_format_for(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".textproto" || ext == ".txtpb" || ext == ".pbtxt" || ext == ".txt") {
    return ScenarioFormat::TextProto;
  }
  if (ext == ".json") {
    return ScenarioFormat::Json;
  }
  const std::string shown = ext.empty() ? "no extension" : "extension '" + ext + "'";
  return Status(StatusCode::kInvalidArgument,
                path.string() + ": " + shown +
                    " is not a scenario format (use .textproto, .txtpb, .pbtxt, .txt or .json)",
                "UNKNOWN_SCENARIO_FORMAT");
}

Result<std::string> read_input_file(const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found) {
    return Status(StatusCode::kNotFound, path.string() + ": no such file");
  }
  if (ec) {
    return Status(StatusCode::kUnavailable, path.string() + ": cannot read: " + ec.message());
  }
  if (std::filesystem::is_directory(st)) {
    return Status(StatusCode::kUnavailable, path.string() + ": cannot read: is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Status(StatusCode::kUnavailable,
                  path.string() + ": cannot read: " + std::strerror(errno));
  }
  // Read with a cap, not to the end: a path may name a device or a pipe
  // (`/dev/zero`) that never ends.
  std::string text;
  std::array<char, 64 * 1024> chunk{};
  while (in && text.size() <= kMaxScenarioFileBytes) {
    in.read(chunk.data(), std::streamsize(chunk.size()));
    text.append(chunk.data(), std::size_t(in.gcount()));
  }
  if (in.bad()) {
    return Status(StatusCode::kUnavailable, path.string() + ": read error");
  }
  if (text.size() > kMaxScenarioFileBytes) {
    return Status(StatusCode::kInvalidArgument,
                  path.string() + ": longer than " + std::to_string(kMaxScenarioFileBytes >> 20) +
                      " MiB; a scenario is a few KiB (is this the right file?)");
  }
  return text;
}

Result<v1::Scenario> load_scenario(const std::filesystem::path& path) {
  Result<ScenarioFormat> format = scenario_format_for(path);
  if (!format.ok()) {
    return format.status();
  }
  Result<std::string> text = read_input_file(path);
  if (!text.ok()) return text.status();
  Result<v1::Scenario> scenario = parse_scenario(text.value(), format.value(), path.string());
  if (!scenario.ok()) return scenario;
  LDEM_RETURN_IF_ERROR(resolve_stations_file(scenario.value(), path.parent_path()));
  return scenario;
}

std::string to_text(const v1::Scenario& scenario) {
  std::string out;
  google::protobuf::TextFormat::PrintToString(scenario, &out);
  return out;
}

std::string to_json(const v1::Scenario& scenario) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  std::string out;
  // Printing a message of a compiled-in type cannot fail.
  (void)google::protobuf::util::MessageToJsonString(scenario, &out, options);
  return out;
}

}  // namespace ldem
