// SPDX-License-Identifier: Apache-2.0
// Study expansion: the count comes first and from lengths alone, so that a
// study of a billion members costs nothing to refuse.
#include "study/study_expansion.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <utility>

namespace ldem {
namespace {

bool valid_axis_name(const std::string& name) {
  if (name.empty() || name.size() > 256) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  }
  return true;
}

std::string axis_field(int a) { return "axes[" + std::to_string(a) + "]"; }

/// The number of values an axis takes, without listing them; 0 when it has none.
std::uint64_t axis_length(const v1::ParameterAxis& axis) {
  switch (axis.values_case()) {
    case v1::ParameterAxis::kList:
      return static_cast<std::uint64_t>(axis.list().values_size());
    case v1::ParameterAxis::kLinear:
      return axis.linear().count();
    case v1::ParameterAxis::kLog:
      return axis.log().count();
    case v1::ParameterAxis::VALUES_NOT_SET:
      break;
  }
  return 0;
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

v1::FieldValue number_value(double number) {
  v1::FieldValue value;
  value.set_number(number);
  return value;
}

/// The range's values: start + (stop - start) i / (count - 1), in log10 for log.
std::vector<v1::FieldValue> range_values(const v1::Range& range, bool log) {
  std::vector<v1::FieldValue> values;
  const double start = log ? std::log10(range.start()) : range.start();
  const double stop = log ? std::log10(range.stop()) : range.stop();
  for (std::uint32_t i = 0; i < range.count(); ++i) {
    // The ends are given exactly, not recomputed.
    double x = range.start();
    if (i + 1 == range.count() && range.count() > 1) {
      x = range.stop();
    } else if (i > 0) {
      const double at = start + (stop - start) * i / (range.count() - 1);
      x = log ? std::pow(10.0, at) : at;
    }
    values.push_back(number_value(x));
  }
  return values;
}

void check_range(const v1::Range& range, bool log, const std::string& field,
                 std::vector<FieldViolation>& violations) {
  if (!std::isfinite(range.start()) || !std::isfinite(range.stop())) {
    violations.push_back({field, "start and stop must be finite, got " +
                                     number_text(range.start()) + " and " +
                                     number_text(range.stop())});
  } else if (log && !(range.start() > 0 && range.stop() > 0)) {
    violations.push_back({field, "a log range needs start and stop > 0, got " +
                                     number_text(range.start()) + " and " +
                                     number_text(range.stop())});
  }
  if (range.count() == 0) violations.push_back({field + ".count", "must be >= 1, got 0"});
}

/// The axis's values as given, checked; violations name `field`.
std::vector<v1::FieldValue> axis_values(const v1::ParameterAxis& axis, const std::string& field,
                                        std::vector<FieldViolation>& violations) {
  switch (axis.values_case()) {
    case v1::ParameterAxis::kList: {
      std::vector<v1::FieldValue> values(axis.list().values().begin(), axis.list().values().end());
      if (values.empty()) violations.push_back({field + ".list", "must hold at least one value"});
      for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string at = field + ".list.values[" + std::to_string(i) + "]";
        if (values[i].kind_case() == v1::FieldValue::KIND_NOT_SET) {
          violations.push_back({at, "has no value: set number, text or flag"});
        } else if (values[i].kind_case() != values[0].kind_case()) {
          violations.push_back({at, "is " + field_value_text(values[i]) +
                                        ", of another kind than the first value " +
                                        field_value_text(values[0])});
        } else if (values[i].kind_case() == v1::FieldValue::kNumber &&
                   !std::isfinite(values[i].number())) {
          violations.push_back({at, "must be finite, got " + field_value_text(values[i])});
        }
      }
      return values;
    }
    case v1::ParameterAxis::kLinear:
      check_range(axis.linear(), false, field + ".linear", violations);
      return range_values(axis.linear(), false);
    case v1::ParameterAxis::kLog:
      check_range(axis.log(), true, field + ".log", violations);
      return range_values(axis.log(), true);
    case v1::ParameterAxis::VALUES_NOT_SET:
      break;
  }
  violations.push_back({field, "has no values: set list, linear or log"});
  return {};
}

}  // namespace

Result<std::uint64_t> count_members(const v1::Study& study) {
  std::vector<FieldViolation> violations;
  const bool zip = study.combine() == v1::COMBINE_ZIP;
  std::uint64_t points = 1;
  bool overflow = false;
  for (int a = 0; a < study.axes_size(); ++a) {
    const std::uint64_t length = axis_length(study.axes(a));
    if (length == 0) {
      violations.push_back({axis_field(a), "axis " + study.axes(a).name() + " has no values"});
    } else if (zip) {
      if (a > 0 && length != axis_length(study.axes(0))) {
        violations.push_back({axis_field(a), "zipped axis " + study.axes(a).name() + " has " +
                                                 std::to_string(length) + " values, axis " +
                                                 study.axes(0).name() + " has " +
                                                 std::to_string(axis_length(study.axes(0)))});
      }
      points = length;
    } else if (points > std::numeric_limits<std::uint64_t>::max() / length) {
      overflow = true;
    } else {
      points *= length;
    }
  }
  if (!violations.empty()) return Status::invalid_argument(std::move(violations));
  const std::uint64_t realisations = std::max<std::uint32_t>(study.realisations(), 1);
  if (overflow || points > std::numeric_limits<std::uint64_t>::max() / realisations) {
    return std::numeric_limits<std::uint64_t>::max();
  }
  return points * realisations;
}

Result<StudyPlan> expand_study(const v1::Study& study, std::uint64_t max_members) {
  Result<std::uint64_t> count = count_members(study);
  if (!count.ok()) return count.status();
  if (count.value() > max_members) {
    const std::string members = count.value() == std::numeric_limits<std::uint64_t>::max()
                                    ? "more than 2^64"
                                    : std::to_string(count.value());
    return Status::invalid_argument(
        {{"axes", "the study has " + members + " members, more than the limit of " +
                      std::to_string(max_members) + " (axis values x realisations)"}});
  }
  StudyPlan plan;
  plan.zip = study.combine() == v1::COMBINE_ZIP;
  plan.realisations = std::max<std::uint32_t>(study.realisations(), 1);
  std::vector<FieldViolation> violations;
  std::set<std::string> names;
  for (int a = 0; a < study.axes_size(); ++a) {
    const v1::ParameterAxis& axis = study.axes(a);
    const std::string field = axis_field(a);
    StudyAxis parsed;
    parsed.name = axis.name();
    if (!valid_axis_name(axis.name())) {
      violations.push_back({field + ".name", "must be [A-Za-z0-9_-]+ (at most 256 bytes), got \"" +
                                                 axis.name() + "\""});
    } else if (!names.insert(axis.name()).second) {
      violations.push_back({field + ".name", "axis name \"" + axis.name() + "\" is used twice"});
    }
    Result<FieldPath> path = parse_field_path(axis.field_path());
    if (!path.ok()) {
      violations.push_back(
          {field + ".field_path", "axis " + axis.name() + ": " + path.status().message()});
    } else {
      parsed.path = std::move(path).value();
    }
    parsed.values = axis_values(axis, field, violations);
    const bool numeric =
        !parsed.values.empty() && parsed.values[0].kind_case() == v1::FieldValue::kNumber;
    if ((axis.has_scale() || axis.has_offset()) && !numeric) {
      violations.push_back(
          {field, "axis " + axis.name() + ": scale and offset apply to numbers only"});
    }
    for (const v1::FieldValue& value : parsed.values) {
      parsed.field_values.push_back(
          numeric ? number_value((axis.has_offset() ? axis.offset() : 0.0) +
                                 (axis.has_scale() ? axis.scale() : 1.0) * value.number())
                  : value);
    }
    plan.point_shape.push_back(parsed.values.size());
    plan.axes.push_back(std::move(parsed));
  }
  if (!violations.empty()) return Status::invalid_argument(std::move(violations));
  if (plan.zip && !plan.axes.empty()) plan.point_shape = {plan.axes[0].values.size()};
  plan.point_count = 1;
  for (std::size_t n : plan.point_shape) plan.point_count *= n;
  plan.members.reserve(plan.point_count * plan.realisations);
  for (std::size_t p = 0; p < plan.point_count; ++p) {
    // Row-major over the axes: the last axis varies fastest.
    std::vector<std::size_t> value_index(plan.axes.size());
    std::size_t rest = p;
    for (std::size_t a = plan.axes.size(); a-- > 0;) {
      if (plan.zip) {
        value_index[a] = p;
      } else {
        value_index[a] = rest % plan.point_shape[a];
        rest /= plan.point_shape[a];
      }
    }
    for (std::uint32_t r = 0; r < plan.realisations; ++r) {
      plan.members.push_back({plan.members.size(), p, value_index, r});
    }
  }
  return plan;
}

void apply_realisation_seeds(v1::Scenario& scenario, std::uint32_t realisation) {
  for (v1::Material& material : *scenario.mutable_materials()) {
    if (material.has_damage()) {
      material.mutable_damage()->set_seed(material.damage().seed() + realisation);
    }
  }
}

Result<v1::Scenario> member_scenario(const v1::Study& study, const StudyPlan& plan,
                                     const StudyMember& member) {
  v1::Scenario scenario = study.base();
  std::vector<FieldViolation> violations;
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    const StudyAxis& axis = plan.axes[a];
    const v1::FieldValue& value = axis.field_values[member.value_index[a]];
    if (Status set = set_field(scenario, axis.path, value); !set.ok()) {
      violations.push_back({"axes[" + std::to_string(a) + "].field_path",
                            "axis " + axis.name + " = " +
                                field_value_text(axis.values[member.value_index[a]]) + " at " +
                                axis.path.text + ": " + set.message()});
    }
  }
  if (!violations.empty()) return Status::invalid_argument(std::move(violations));
  apply_realisation_seeds(scenario, member.realisation);
  scenario.set_name(study.base().name() + ".m" + std::to_string(member.index));
  return scenario;
}

Result<v1::Scenario> reference_scenario(const v1::Study& study, std::uint32_t realisation) {
  v1::Scenario scenario = study.base();
  std::vector<FieldViolation> violations;
  const v1::Reference& reference = study.reference();
  for (int i = 0; i < reference.settings_size(); ++i) {
    const v1::FieldSetting& setting = reference.settings(i);
    const std::string field = "reference.settings[" + std::to_string(i) + "]";
    Result<FieldPath> path = parse_field_path(setting.field_path());
    Status set = path.ok() ? set_field(scenario, path.value(), setting.value()) : path.status();
    if (!set.ok()) violations.push_back({field, setting.field_path() + ": " + set.message()});
  }
  // Removals after every setting, so that a setting may address an element
  // a removal shifts.
  if (violations.empty()) {
    for (int i = 0; i < reference.removals_size(); ++i) {
      const std::string field = "reference.removals[" + std::to_string(i) + "]";
      Result<FieldPath> path = parse_field_path(reference.removals(i));
      Status removed = path.ok() ? remove_element(scenario, path.value()) : path.status();
      if (!removed.ok()) {
        violations.push_back({field, reference.removals(i) + ": " + removed.message()});
      }
    }
  }
  if (!violations.empty()) return Status::invalid_argument(std::move(violations));
  apply_realisation_seeds(scenario, realisation);
  scenario.set_name(study.base().name() + ".reference.r" + std::to_string(realisation));
  return scenario;
}

std::string member_label(const StudyPlan& plan, const StudyMember& member) {
  std::string label;
  for (std::size_t a = 0; a < plan.axes.size(); ++a) {
    label += (a > 0 ? " " : "") + plan.axes[a].name + "=" +
             field_value_text(plan.axes[a].values[member.value_index[a]]);
  }
  if (plan.realisations > 1) {
    if (!label.empty()) label += ' ';
    label += "realisation=";
    label += std::to_string(member.realisation);
  }
  return label.empty() ? "base" : label;
}

}  // namespace ldem
