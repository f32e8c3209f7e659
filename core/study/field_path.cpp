// SPDX-License-Identifier: Apache-2.0
// Field paths by protobuf reflection: every error says which segment failed
// and why, since a study's author sees only the path they wrote.
#include "study/field_path.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <utility>

#include "common/nearest_name.hpp"

namespace ldem {
namespace {

namespace pb = google::protobuf;

Status invalid(std::string message) {
  return Status(StatusCode::kInvalidArgument, std::move(message));
}

bool is_name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool is_name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// "did you mean x?" for a slip, else the list of the message's fields.
std::string unknown_field(const pb::Descriptor& message, const std::string& name) {
  std::vector<std::string> names;
  std::string listed;
  for (int i = 0; i < message.field_count(); ++i) {
    names.push_back(message.field(i)->name());
    listed += (i > 0 ? ", " : "") + message.field(i)->name();
  }
  std::string text = "unknown field \"" + name + "\" in " + message.full_name();
  if (const auto nearest = nearest_name(name, names)) {
    return text + "; did you mean \"" + *nearest + "\"?";
  }
  return text + "; its fields are " + listed;
}

/// The element `segment` selects of the repeated field `field` of `message`.
Result<int> select_element(const pb::Message& message, const pb::FieldDescriptor& field,
                           const PathSegment& segment) {
  const pb::Reflection& reflection = *message.GetReflection();
  const int size = reflection.FieldSize(message, &field);
  if (segment.index) {
    if (*segment.index >= static_cast<std::size_t>(size)) {
      return invalid(segment.text() + ": index " + std::to_string(*segment.index) +
                     " is out of range, " + field.name() + " has " + std::to_string(size) +
                     " element" + (size == 1 ? "" : "s"));
    }
    return static_cast<int>(*segment.index);
  }
  if (field.cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
    return invalid(segment.text() + ": a [field=value] selector needs a repeated message field, " +
                   field.name() + " holds scalars");
  }
  const pb::FieldDescriptor* key = field.message_type()->FindFieldByName(*segment.key_field);
  if (key == nullptr) {
    return invalid(segment.text() + ": " +
                   unknown_field(*field.message_type(), *segment.key_field));
  }
  if (key->cpp_type() != pb::FieldDescriptor::CPPTYPE_STRING || key->is_repeated()) {
    return invalid(segment.text() + ": the selector's field " + key->name() +
                   " is not a string field");
  }
  std::optional<int> found;
  std::string present;
  for (int i = 0; i < size; ++i) {
    const pb::Message& element = reflection.GetRepeatedMessage(message, &field, i);
    const std::string value = element.GetReflection()->GetString(element, key);
    present += (i > 0 ? ", \"" : "\"") + value + "\"";
    if (value != *segment.key_value) continue;
    if (found) {
      return invalid(segment.text() + ": elements " + std::to_string(*found) + " and " +
                     std::to_string(i) + " both have " + key->name() + " \"" + *segment.key_value +
                     "\"; select one by index");
    }
    found = i;
  }
  if (!found) {
    return invalid(segment.text() + ": no element of " + field.name() + " has " + key->name() +
                   " \"" + *segment.key_value + "\"" +
                   (size == 0 ? std::string(" (it is empty)") : "; there are " + present));
  }
  return *found;
}

/// Where a path ends: the message holding the last field, that field, and
/// the element the last segment selects (if it selects one).
struct Target {
  pb::Message* message = nullptr;
  const pb::FieldDescriptor* field = nullptr;
  std::optional<int> element;
};

/// Walks `path` on `root`; `indexed` (if given) receives the path with each
/// selector as the index it selects.
Result<Target> resolve(pb::Message& root, const FieldPath& path, std::string* indexed = nullptr) {
  pb::Message* message = &root;
  for (std::size_t s = 0; s < path.segments.size(); ++s) {
    const PathSegment& segment = path.segments[s];
    const pb::Descriptor& type = *message->GetDescriptor();
    const pb::FieldDescriptor* field = type.FindFieldByName(segment.field);
    if (field == nullptr) return invalid(segment.field + ": " + unknown_field(type, segment.field));
    if (segment.selects_element() && !field->is_repeated()) {
      return invalid(segment.text() + ": " + field->name() +
                     " is not a repeated field, so it takes no [...] selector");
    }
    std::optional<int> element;
    if (segment.selects_element()) {
      Result<int> selected = select_element(*message, *field, segment);
      if (!selected.ok()) return selected.status();
      element = selected.value();
    }
    if (indexed != nullptr) {
      if (s > 0) *indexed += '.';
      *indexed += field->name();
      if (element) *indexed += "[" + std::to_string(*element) + "]";
    }
    if (s + 1 == path.segments.size()) return Target{message, field, element};
    if (field->cpp_type() != pb::FieldDescriptor::CPPTYPE_MESSAGE) {
      return invalid(segment.text() + ": " + field->name() + " is a scalar, it has no field " +
                     path.segments[s + 1].field);
    }
    if (field->is_repeated() && !element) {
      return invalid(segment.text() + ": " + field->name() +
                     " is a repeated field: select an element with [index] or [field=value]");
    }
    const pb::Reflection& reflection = *message->GetReflection();
    message = element ? reflection.MutableRepeatedMessage(message, field, *element)
                      : reflection.MutableMessage(message, field);
  }
  return invalid("the field path is empty");
}

/// The number as a whole value within [lowest, highest], or why not.
template <typename Int>
Result<Int> whole_number(const std::string& where, double number) {
  char text[160];
  if (!std::isfinite(number) || number != std::floor(number)) {
    std::snprintf(text, sizeof text, ": an integer field needs a whole number, got %.17g", number);
    return invalid(where + text);
  }
  // max() + 1 is a power of two, exact as a double even where max() is not.
  const double lowest = static_cast<double>(std::numeric_limits<Int>::lowest());
  const double beyond = static_cast<double>(std::numeric_limits<Int>::max()) + 1.0;
  if (number < lowest || number >= beyond) {
    std::snprintf(text, sizeof text, ": %.17g is out of range for this integer field", number);
    return invalid(where + text);
  }
  return static_cast<Int>(number);
}

const char* kind_name(const v1::FieldValue& value) {
  switch (value.kind_case()) {
    case v1::FieldValue::kNumber:
      return "a number";
    case v1::FieldValue::kText:
      return "a text";
    case v1::FieldValue::kFlag:
      return "a flag";
    case v1::FieldValue::KIND_NOT_SET:
      break;
  }
  return "no value";
}

Status wrong_kind(const std::string& where, const pb::FieldDescriptor& field, const char* wanted,
                  const v1::FieldValue& value) {
  return invalid(where + ": " + field.name() + " is a " + field.type_name() + " field and takes " +
                 wanted + ", got " + kind_name(value) +
                 (value.kind_case() == v1::FieldValue::KIND_NOT_SET
                      ? ""
                      : " (" + field_value_text(value) + ")"));
}

}  // namespace

std::string PathSegment::text() const {
  if (index) return field + "[" + std::to_string(*index) + "]";
  if (key_field) return field + "[" + *key_field + "=" + *key_value + "]";
  return field;
}

Result<FieldPath> parse_field_path(std::string_view text) {
  FieldPath path{std::string(text), {}};
  auto error = [&](std::size_t at, const std::string& what) {
    return invalid("field path \"" + std::string(text) + "\", at " + std::to_string(at) + ": " +
                   what);
  };
  if (text.empty()) return invalid("the field path is empty");
  std::size_t i = 0;
  while (true) {
    PathSegment segment;
    if (i >= text.size() || !is_name_start(text[i])) {
      return error(i, "expected a field name");
    }
    const std::size_t name_start = i;
    while (i < text.size() && is_name_char(text[i])) ++i;
    segment.field = std::string(text.substr(name_start, i - name_start));
    if (i < text.size() && text[i] == '[') {
      const std::size_t close = text.find(']', i);
      if (close == std::string_view::npos) return error(i, "'[' without its ']'");
      const std::string_view inside = text.substr(i + 1, close - i - 1);
      const std::size_t equals = inside.find('=');
      if (equals == std::string_view::npos) {
        if (inside.empty()) return error(i + 1, "expected an index or field=value inside [ ]");
        std::size_t index = 0;
        for (std::size_t d = 0; d < inside.size(); ++d) {
          if (!std::isdigit(static_cast<unsigned char>(inside[d]))) {
            return error(i + 1 + d,
                         "an index is decimal digits, got \"" + std::string(inside) + "\"");
          }
          if (index > (std::numeric_limits<std::size_t>::max() - 9) / 10) {
            return error(i + 1, "index " + std::string(inside) + " is too large");
          }
          index = index * 10 + static_cast<std::size_t>(inside[d] - '0');
        }
        segment.index = index;
      } else {
        const std::string_view key = inside.substr(0, equals);
        bool key_ok = !key.empty() && is_name_start(key[0]);
        for (char c : key) key_ok = key_ok && is_name_char(c);
        if (!key_ok) return error(i + 1, "expected a field name before '='");
        if (equals + 1 == inside.size()) return error(i + 1 + equals, "expected a value after '='");
        segment.key_field = std::string(key);
        segment.key_value = std::string(inside.substr(equals + 1));
      }
      i = close + 1;
    }
    path.segments.push_back(std::move(segment));
    if (i == text.size()) return path;
    if (text[i] != '.')
      return error(i, "expected '.' or '[', got '" + std::string(1, text[i]) + "'");
    ++i;
  }
}

Status set_field(pb::Message& root, const FieldPath& path, const v1::FieldValue& value) {
  Result<Target> target = resolve(root, path);
  if (!target.ok()) return target.status();
  pb::Message& message = *target->message;
  const pb::FieldDescriptor& field = *target->field;
  const std::string where = path.segments.back().text();
  if (field.cpp_type() == pb::FieldDescriptor::CPPTYPE_MESSAGE) {
    std::string fields;
    for (int i = 0; i < field.message_type()->field_count(); ++i) {
      fields += (i > 0 ? ", " : "") + field.message_type()->field(i)->name();
    }
    return invalid(where + ": " + field.name() + " is a message (" +
                   field.message_type()->full_name() + "), not a scalar: name one of its fields (" +
                   fields + ")");
  }
  if (field.is_repeated() && !target->element) {
    return invalid(where + ": " + field.name() +
                   " is a repeated field: select an element with [index]");
  }
  const pb::Reflection& r = *message.GetReflection();
  const std::optional<int> element = target->element;
  const bool number = value.kind_case() == v1::FieldValue::kNumber;
  switch (field.cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_DOUBLE:
    case pb::FieldDescriptor::CPPTYPE_FLOAT: {
      if (!number) return wrong_kind(where, field, "a number", value);
      if (field.cpp_type() == pb::FieldDescriptor::CPPTYPE_FLOAT) {
        const float f = static_cast<float>(value.number());
        element ? r.SetRepeatedFloat(&message, &field, *element, f)
                : r.SetFloat(&message, &field, f);
      } else {
        element ? r.SetRepeatedDouble(&message, &field, *element, value.number())
                : r.SetDouble(&message, &field, value.number());
      }
      return {};
    }
    case pb::FieldDescriptor::CPPTYPE_INT32: {
      if (!number) return wrong_kind(where, field, "a number", value);
      Result<std::int32_t> v = whole_number<std::int32_t>(where, value.number());
      if (!v.ok()) return v.status();
      element ? r.SetRepeatedInt32(&message, &field, *element, v.value())
              : r.SetInt32(&message, &field, v.value());
      return {};
    }
    case pb::FieldDescriptor::CPPTYPE_INT64: {
      if (!number) return wrong_kind(where, field, "a number", value);
      Result<std::int64_t> v = whole_number<std::int64_t>(where, value.number());
      if (!v.ok()) return v.status();
      element ? r.SetRepeatedInt64(&message, &field, *element, v.value())
              : r.SetInt64(&message, &field, v.value());
      return {};
    }
    case pb::FieldDescriptor::CPPTYPE_UINT32: {
      if (!number) return wrong_kind(where, field, "a number", value);
      Result<std::uint32_t> v = whole_number<std::uint32_t>(where, value.number());
      if (!v.ok()) return v.status();
      element ? r.SetRepeatedUInt32(&message, &field, *element, v.value())
              : r.SetUInt32(&message, &field, v.value());
      return {};
    }
    case pb::FieldDescriptor::CPPTYPE_UINT64: {
      if (!number) return wrong_kind(where, field, "a number", value);
      Result<std::uint64_t> v = whole_number<std::uint64_t>(where, value.number());
      if (!v.ok()) return v.status();
      element ? r.SetRepeatedUInt64(&message, &field, *element, v.value())
              : r.SetUInt64(&message, &field, v.value());
      return {};
    }
    case pb::FieldDescriptor::CPPTYPE_BOOL:
      if (value.kind_case() != v1::FieldValue::kFlag) {
        return wrong_kind(where, field, "a flag", value);
      }
      element ? r.SetRepeatedBool(&message, &field, *element, value.flag())
              : r.SetBool(&message, &field, value.flag());
      return {};
    case pb::FieldDescriptor::CPPTYPE_STRING:
      if (field.type() == pb::FieldDescriptor::TYPE_BYTES) {
        return invalid(where + ": " + field.name() + " is a bytes field, which a study cannot set");
      }
      if (value.kind_case() != v1::FieldValue::kText) {
        return wrong_kind(where, field, "a text", value);
      }
      element ? r.SetRepeatedString(&message, &field, *element, value.text())
              : r.SetString(&message, &field, value.text());
      return {};
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      if (value.kind_case() != v1::FieldValue::kText) {
        return wrong_kind(where, field, "a text (the enum value's name)", value);
      }
      const pb::EnumDescriptor& type = *field.enum_type();
      const pb::EnumValueDescriptor* chosen = type.FindValueByName(value.text());
      if (chosen == nullptr) {
        std::vector<std::string> names;
        std::string listed;
        for (int i = 0; i < type.value_count(); ++i) {
          names.push_back(type.value(i)->name());
          listed += (i > 0 ? ", " : "") + type.value(i)->name();
        }
        const auto nearest = nearest_name(value.text(), names);
        return invalid(
            where + ": \"" + value.text() + "\" is not a value of " + type.full_name() +
            (nearest ? "; did you mean \"" + *nearest + "\"?" : "; its values are " + listed));
      }
      element ? r.SetRepeatedEnum(&message, &field, *element, chosen)
              : r.SetEnum(&message, &field, chosen);
      return {};
    }
    case pb::FieldDescriptor::CPPTYPE_MESSAGE:
      break;
  }
  return invalid(where + ": " + field.name() + " cannot be set");
}

Result<std::string> indexed_path(pb::Message& root, const FieldPath& path) {
  std::string indexed;
  Result<Target> target = resolve(root, path, &indexed);
  if (!target.ok()) return target.status();
  return indexed;
}

Status remove_element(pb::Message& root, const FieldPath& path) {
  Result<Target> target = resolve(root, path);
  if (!target.ok()) return target.status();
  if (!target->element) {
    return invalid(path.segments.back().text() +
                   ": a removal must select an element of a repeated field ([index] or "
                   "[field=value])");
  }
  // Moves the element to the end, then drops it: the others keep their order.
  pb::Message& message = *target->message;
  const pb::Reflection& r = *message.GetReflection();
  const int size = r.FieldSize(message, target->field);
  for (int i = *target->element; i + 1 < size; ++i) {
    r.SwapElements(&message, target->field, i, i + 1);
  }
  r.RemoveLast(&message, target->field);
  return {};
}

std::string field_value_text(const v1::FieldValue& value) {
  switch (value.kind_case()) {
    case v1::FieldValue::kNumber: {
      char text[32];
      std::snprintf(text, sizeof text, "%.10g", value.number());
      return text;
    }
    case v1::FieldValue::kText:
      return "\"" + value.text() + "\"";
    case v1::FieldValue::kFlag:
      return value.flag() ? "true" : "false";
    case v1::FieldValue::KIND_NOT_SET:
      break;
  }
  return "(no value)";
}

}  // namespace ldem
