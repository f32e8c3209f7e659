// SPDX-License-Identifier: Apache-2.0
// "Did you mean ...?": the known name nearest a misspelt one, by edit
// distance, for the scenario parser's unknown fields and ldemctl's unknown
// commands.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ldem {

/// Levenshtein distance (insertions, deletions, substitutions), case-blind.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest `name`, if it is close enough to be a slip: at most
/// max(1, |name| / 3) edits away, or `name` a prefix of it (a truncated word);
/// the first of equally near ones.
std::optional<std::string> nearest_name(std::string_view name,
                                        const std::vector<std::string>& candidates);

}  // namespace ldem
