// SPDX-License-Identifier: Apache-2.0
#include "model/field_text.hpp"

#include <cstdio>

namespace ldem {

std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string sci(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

// Built by appending: GCC 12 at -O3 warns (-Wrestrict, a false positive)
// about chains of operator+ on temporaries here.
std::string vec(const Vec3& v) {
  std::string out = "(";
  out += num(v.x);
  out += ", ";
  out += num(v.y);
  out += ", ";
  out += num(v.z);
  out += ")";
  return out;
}

std::string box_text(const Box& b) {
  std::string out = "[";
  for (int a = 0; a < 3; ++a) {
    if (a > 0) out += "] x [";
    out += num(b.min[a]);
    out += ", ";
    out += num(b.max[a]);
  }
  out += "]";
  return out;
}

std::string at(std::string_view path, int i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

std::string excitation_field(const Model& model, std::size_t i) {
  const ExcitationModel& e = model.excitations[i];
  // Without stages the model has one implicit stage, and only it is unnamed.
  if (model.stages.size() <= 1 && (model.stages.empty() || model.stages[0].name.empty())) {
    return at("excitations", int(i));
  }
  int within_stage = 0;
  for (std::size_t k = 0; k < i; ++k) within_stage += model.excitations[k].stage == e.stage;
  return at(at("stages", int(e.stage)) + ".excitations", within_stage);
}

}  // namespace ldem
