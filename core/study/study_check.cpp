// SPDX-License-Identifier: Apache-2.0
// The whole-study check: every problem of every member, named so that the
// author finds the axis and the value that caused it.
#include "study/study_check.hpp"

#include <cctype>
#include <set>
#include <string>
#include <utility>

#include "model/result_estimate.hpp"
#include "model/validate.hpp"

namespace ldem {
namespace {

bool valid_study_name(const std::string& name) {
  if (name.empty() || name.size() > 256) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      return false;
    }
  }
  return true;
}

bool has_line(const v1::Scenario& scenario, const std::string& name) {
  for (const v1::LineProbe& line : scenario.outputs().lines()) {
    if (line.name() == name) return true;
  }
  return false;
}

bool has_probe(const v1::Scenario& scenario, const std::string& name) {
  for (const v1::PointProbe& probe : scenario.outputs().probes()) {
    if (probe.name() == name) return true;
  }
  return false;
}

/// Each summary's line or probe missing from `scenario`, as violations
/// naming `who` (a member or the reference); a summary already `reported`
/// is not reported again.
void check_records(const v1::Study& study, const v1::Scenario& scenario, const std::string& who,
                   bool reference, std::vector<bool>& reported,
                   std::vector<FieldViolation>& violations) {
  for (int s = 0; s < study.summaries_size(); ++s) {
    if (reported[s]) continue;
    const v1::Summary& summary = study.summaries(s);
    const std::size_t before = violations.size();
    const std::string field = "summaries[" + std::to_string(s) + "]";
    std::string line;
    if (summary.has_peak_displacement() && !reference) line = summary.peak_displacement().line();
    if (summary.has_reduction_ratio()) line = summary.reduction_ratio().line();
    if (!line.empty() && !has_line(scenario, line)) {
      violations.push_back({field, "summary " + summary.name() + " reads line \"" + line +
                                       "\", which " + who + " does not record (outputs.lines)"});
    }
    if (summary.has_arrival_time() && !reference &&
        !has_probe(scenario, summary.arrival_time().probe())) {
      violations.push_back({field, "summary " + summary.name() + " reads probe \"" +
                                       summary.arrival_time().probe() + "\", which " + who +
                                       " does not record (outputs.probes)"});
    }
    reported[s] = violations.size() > before;
  }
}

/// The axis that sets `field` (a validator's field path) in `scenario`, if any.
const StudyAxis* axis_setting(const StudyPlan& plan, v1::Scenario& scenario,
                              const std::string& field) {
  for (const StudyAxis& axis : plan.axes) {
    Result<std::string> path = indexed_path(scenario, axis.path);
    if (path.ok() && field == path.value()) return &axis;
  }
  return nullptr;
}

MemberFacts facts_of(const Model& model) {
  return {model.report.nodes, model.report.bars, estimate_steps(model)};
}

}  // namespace

Result<CheckedStudy> check_study(const v1::Study& study, std::uint64_t max_members) {
  Result<StudyPlan> plan = expand_study(study, max_members);
  std::vector<FieldViolation> violations;
  if (!valid_study_name(study.name())) {
    violations.push_back(
        {"name", "must be [A-Za-z0-9_.-]+ (at most 256 bytes), got \"" + study.name() + "\""});
  }
  if (!plan.ok()) {
    // An oversized study stops here: nothing of it is looked at further.
    for (const FieldViolation& v : plan.status().violations()) violations.push_back(v);
    return Status::invalid_argument(std::move(violations));
  }
  if (!study.has_base()) violations.push_back({"base", "the base scenario must be set"});
  for (FieldViolation& v : check_summaries(study)) violations.push_back(std::move(v));
  if (!violations.empty()) return Status::invalid_argument(std::move(violations));

  CheckedStudy checked;
  checked.plan = std::move(plan).value();
  checked.quantities = summary_quantities(study);
  int failing = 0;
  std::vector<bool> reported(study.summaries_size(), false);
  // A value that cannot be set fails every member that has it: said once.
  std::set<std::string> unsettable;
  for (const StudyMember& member : checked.plan.members) {
    if (failing >= kMaxMembersReported) {
      violations.push_back({"axes", "checking stopped after " +
                                        std::to_string(kMaxMembersReported) +
                                        " members with problems"});
      break;
    }
    const std::string who =
        "member " + std::to_string(member.index) + " (" + member_label(checked.plan, member) + ")";
    const std::size_t before = violations.size();
    Result<v1::Scenario> scenario = member_scenario(study, checked.plan, member);
    if (!scenario.ok()) {
      for (const FieldViolation& v : scenario.status().violations()) {
        if (unsettable.insert(v.field + v.reason).second) {
          violations.push_back({v.field, who + ": " + v.reason});
        }
      }
    } else {
      Result<Model> model = validate(scenario.value());
      if (!model.ok()) {
        for (const FieldViolation& v : model.status().violations()) {
          const StudyAxis* axis = axis_setting(checked.plan, scenario.value(), v.field);
          violations.push_back(
              {v.field, who + ": " + v.reason +
                            (axis ? " (the field axis " + axis->name + " sets)" : std::string())});
        }
      } else {
        checked.members.push_back(facts_of(model.value()));
      }
      check_records(study, scenario.value(), who, false, reported, violations);
    }
    if (violations.size() > before) ++failing;
  }
  if (study.has_reference()) {
    for (std::uint32_t r = 0; r < checked.plan.realisations; ++r) {
      const std::string who = "the reference (realisation " + std::to_string(r) + ")";
      Result<v1::Scenario> scenario = reference_scenario(study, r);
      if (!scenario.ok()) {
        for (const FieldViolation& v : scenario.status().violations()) violations.push_back(v);
        break;  // the same settings fail in every realisation
      }
      Result<Model> model = validate(scenario.value());
      if (!model.ok()) {
        for (const FieldViolation& v : model.status().violations()) {
          violations.push_back({"reference", who + ": " + v.field + ": " + v.reason});
        }
        break;
      }
      checked.references.push_back(facts_of(model.value()));
      check_records(study, scenario.value(), who, true, reported, violations);
    }
  }
  if (!violations.empty()) return Status::invalid_argument(std::move(violations));
  return checked;
}

}  // namespace ldem
