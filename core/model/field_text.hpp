// SPDX-License-Identifier: Apache-2.0
// How values and field paths are written in violations and warnings, so
// that every check (validate, prepare) shows them alike.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "model/model.hpp"

namespace ldem {

inline constexpr std::array<const char*, 3> kAxisNames{"x", "y", "z"};

std::string num(double v);  // %.6g
std::string sci(double v);  // %.3e
std::string vec(const Vec3& v);
std::string box_text(const Box& b);
/// `path[i]`.
std::string at(std::string_view path, int i);
std::string quoted(const std::string& s);
/// The field path of model.excitations[i] in its scenario: `excitations[i]`,
/// or `stages[s].excitations[j]` when the scenario has stages.
std::string excitation_field(const Model& model, std::size_t i);

}  // namespace ldem
