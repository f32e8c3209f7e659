// SPDX-License-Identifier: Apache-2.0
// `ldemctl study plan STUDY`: the members a study expands to, their size
// and an estimate of the cost, without running or submitting anything.
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "commands/study.hpp"
#include "common/json.hpp"
#include "exit_codes.hpp"

namespace ldem::cli {
namespace {

/// The rate the core-hour estimate assumes unless told: bar updates per
/// second on one core of a quiet machine, an assumption (docs/studies.md
/// gives what runs with damage and a loaded machine reach instead).
constexpr double kDefaultPlanningRate = 1e8;

struct PlanOptions {
  std::string study;
  std::uint64_t max_members = kDefaultMaxStudyMembers;
  double rate = kDefaultPlanningRate;
};

struct Totals {
  double node_steps = 0, bar_steps = 0;
};

Totals totals_of(const CheckedStudy& checked) {
  Totals t;
  auto add = [&](const MemberFacts& f) {
    t.node_steps += static_cast<double>(f.nodes) * static_cast<double>(f.steps);
    t.bar_steps += static_cast<double>(f.bars) * static_cast<double>(f.steps);
  };
  for (const MemberFacts& f : checked.members) add(f);
  for (const MemberFacts& f : checked.references) add(f);
  return t;
}

/// The shortest text that reads back to the same double (0.004, not
/// 0.0040000000000000001): axis values are what people typed.
std::string shortest_number(double value) {
  for (int digits = 1; digits < 17; ++digits) {
    char format[8];
    std::snprintf(format, sizeof format, "%%.%dg", digits);
    const std::string text = json_number(value, format);
    if (std::strtod(text.c_str(), nullptr) == value) return text;
  }
  return json_number(value);
}

std::string value_json(const v1::FieldValue& value) {
  switch (value.kind_case()) {
    case v1::FieldValue::kNumber:
      return shortest_number(value.number());
    case v1::FieldValue::kText:
      return json_quote(value.text());
    case v1::FieldValue::kFlag:
      return value.flag() ? "true" : "false";
    case v1::FieldValue::KIND_NOT_SET:
      break;
  }
  return "null";
}

void print_json(const LoadedStudy& loaded, const PlanOptions& o) {
  const StudyPlan& plan = loaded.checked.plan;
  const Totals t = totals_of(loaded.checked);
  std::string axes;
  for (const StudyAxis& axis : plan.axes) {
    axes += (axes.empty() ? "" : ", ") +
            JsonObject()
                .string("name", axis.name)
                .string("field_path", axis.path.text)
                .raw("values", json_array(axis.values, value_json))
                .raw("field_values", json_array(axis.field_values, value_json))
                .str();
  }
  std::string members;
  for (const StudyMember& m : plan.members) {
    JsonObject values;
    for (std::size_t a = 0; a < plan.axes.size(); ++a) {
      values.raw(plan.axes[a].name, value_json(plan.axes[a].values[m.value_index[a]]));
    }
    const MemberFacts& f = loaded.checked.members[m.index];
    members += (members.empty() ? "\n    " : ",\n    ") + JsonObject()
                                                              .integer("member", m.index)
                                                              .integer("point", m.point)
                                                              .integer("realisation", m.realisation)
                                                              .raw("values", values.str())
                                                              .integer("nodes", f.nodes)
                                                              .integer("bars", f.bars)
                                                              .integer("steps_estimate", f.steps)
                                                              .str();
  }
  std::vector<std::string> quantities;
  for (const SummaryQuantity& q : loaded.checked.quantities) quantities.push_back(q.name);
  const std::string json =
      JsonObject()
          .boolean("ok", true)
          .string("name", loaded.study.name())
          .integer("members", plan.members.size())
          .integer("references", loaded.checked.references.size())
          .integer("realisations", plan.realisations)
          .string("combine", plan.zip ? "zip" : "product")
          .raw("axes", "[" + axes + "]")
          .raw("quantities", json_array(quantities, json_quote))
          .number("node_steps", t.node_steps, "%.6g")
          .number("bar_steps", t.bar_steps, "%.6g")
          .number("bar_updates_per_second", o.rate, "%.6g")
          .number("core_hours_estimate", t.bar_steps / o.rate / 3600.0, "%.6g")
          .integer("max_parallel", std::max<std::uint32_t>(loaded.study.max_parallel(), 1))
          .raw("rows", "[" + members + (members.empty() ? "]" : "\n  ]"))
          .str();
  std::printf("%s\n", json.c_str());
}

void print_text(const LoadedStudy& loaded, const PlanOptions& o) {
  const StudyPlan& plan = loaded.checked.plan;
  const Totals t = totals_of(loaded.checked);
  std::string shape;
  for (std::size_t n : plan.point_shape) shape += (shape.empty() ? "" : " x ") + std::to_string(n);
  const std::size_t references = loaded.checked.references.size();
  std::string head = "study " + loaded.study.name() + ": " + std::to_string(plan.members.size()) +
                     " members (" + (shape.empty() ? "one point" : shape + " points") + " x " +
                     std::to_string(plan.realisations) + " realisation" +
                     (plan.realisations == 1 ? "" : "s") + ", " +
                     (plan.zip ? "zipped" : "full product") + ")";
  if (references > 0) {
    head += " + " + std::to_string(references) + " reference run" + (references == 1 ? "" : "s");
  }
  std::printf("%s\n", head.c_str());
  for (const StudyAxis& axis : plan.axes) {
    std::string values;
    for (const v1::FieldValue& v : axis.values) {
      values += (values.empty() ? "" : ", ") + field_value_text(v);
    }
    std::printf("  axis %s -> %s: %s\n", axis.name.c_str(), axis.path.text.c_str(), values.c_str());
  }
  std::printf("%7s  %-40s %10s %10s %10s\n", "member", "values", "nodes", "bars", "steps");
  for (const StudyMember& m : plan.members) {
    const MemberFacts& f = loaded.checked.members[m.index];
    std::printf("%7zu  %-40s %10llu %10llu %10llu\n", m.index, member_label(plan, m).c_str(),
                static_cast<unsigned long long>(f.nodes), static_cast<unsigned long long>(f.bars),
                static_cast<unsigned long long>(f.steps));
  }
  for (std::size_t r = 0; r < loaded.checked.references.size(); ++r) {
    const MemberFacts& f = loaded.checked.references[r];
    std::printf("%7s  %-40s %10llu %10llu %10llu\n", "ref",
                ("reference r" + std::to_string(r)).c_str(),
                static_cast<unsigned long long>(f.nodes), static_cast<unsigned long long>(f.bars),
                static_cast<unsigned long long>(f.steps));
  }
  std::printf(
      "total: %.4g node-steps (nodes x steps), %.4g bar updates; about %.3g core-hours at "
      "%.3g bar updates/s per core\n"
      "(steps are validate's estimate, dt = 0.5 L / v_P, which errs large; members at once: %u)\n",
      t.node_steps, t.bar_steps, t.bar_steps / o.rate / 3600.0, o.rate,
      std::max<std::uint32_t>(loaded.study.max_parallel(), 1));
}

}  // namespace

void add_study_plan_command(CLI::App& study, const GlobalOptions& global, int& exit_code) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* cmd = study.add_subcommand(
      "plan", "The members a study expands to, their size and cost (nothing is run)");
  cmd->footer(
      "Example:\n  ldemctl study plan examples/studies/barrier_design.textproto\n"
      "  ldemctl -o json study plan examples/studies/ensemble.textproto");
  cmd->add_option("study", options->study, "Study file (.textproto or .json)")->required();
  cmd->add_option("--max-members", options->max_members, "The most members a study may have")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--bar-updates-per-second", options->rate,
                  "The rate the core-hour estimate assumes, per core")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([options, &global, &exit_code] {
    auto loaded = load_and_check_study(options->study, options->max_members, global, exit_code);
    if (!loaded) return;
    if (global.json()) {
      print_json(*loaded, *options);
    } else {
      print_text(*loaded, *options);
    }
    exit_code = kExitOk;
  });
}

}  // namespace ldem::cli
