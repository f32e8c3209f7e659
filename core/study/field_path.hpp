// SPDX-License-Identifier: Apache-2.0
// Field paths into a scenario (`regions[0].box.max.z`,
// `materials[name=concrete].young_modulus`): parsed once, then resolved on a
// message by protobuf reflection to set one scalar or remove one element of a
// repeated field, with every value's type checked (docs/studies.md).
#pragma once

#include <google/protobuf/message.h>

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/study.pb.h"

namespace ldem {

/// One step of a path: a field, and for a repeated field which element.
struct PathSegment {
  std::string field;
  std::optional<std::size_t> index;                 // `[3]`
  std::optional<std::string> key_field, key_value;  // `[name=concrete]`

  bool selects_element() const { return index.has_value() || key_field.has_value(); }
  /// The segment as written (`materials[name=concrete]`).
  std::string text() const;
};

struct FieldPath {
  std::string text;  // as given
  std::vector<PathSegment> segments;
};

/// Parses `a.b[3].c` and `a[key=value].c`. Field names are
/// [A-Za-z_][A-Za-z0-9_]*; an index is decimal digits; a key value is any
/// text without ']'. kInvalidArgument whose message says what is wrong and
/// where (the character position, 0-based).
Result<FieldPath> parse_field_path(std::string_view text);

/// Sets the scalar field `path` ends at in `root` to `value`, creating unset
/// messages on the way (and so selecting a oneof's member). The value's kind
/// must suit the field (study.proto's FieldValue). kInvalidArgument whose
/// message names the segment and why: an unknown field (with the nearest name
/// or the list of fields), an index out of range (with the element count), a
/// key that matches no element or several, an element selector on a field
/// that is not repeated, a path that ends at a message or a repeated field, a
/// value of the wrong kind, a number not whole or out of range for an integer
/// field, an unknown enum value name. On error `root` may have gained the
/// unset messages on the way: callers set fields on a copy.
Status set_field(google::protobuf::Message& root, const FieldPath& path,
                 const v1::FieldValue& value);

/// The path with each [field=value] selector replaced by the index it selects
/// in `root` (`materials[1].young_modulus`): the form of the validator's field
/// paths. Errors as set_field's (for the selectors).
Result<std::string> indexed_path(google::protobuf::Message& root, const FieldPath& path);

/// Removes the element of a repeated message field `path` selects (its last
/// segment must select an element). Errors as set_field's.
Status remove_element(google::protobuf::Message& root, const FieldPath& path);

/// The value as people read it: a number with %.10g, a text quoted, a flag
/// true/false.
std::string field_value_text(const v1::FieldValue& value);

}  // namespace ldem
