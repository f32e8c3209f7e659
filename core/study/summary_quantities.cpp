// SPDX-License-Identifier: Apache-2.0
// Summary quantities and the checks of the summaries' own fields.
#include "study/summary_quantities.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>

namespace ldem {
namespace {

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 256) return false;
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) {
      return false;
    }
  }
  return true;
}

std::string position_name(const std::string& summary, double x_prime_over_lambda_min) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x_prime_over_lambda_min);
  return summary + "_at_" + text;
}

}  // namespace

std::vector<SummaryQuantity> summary_quantities(const v1::Study& study) {
  std::vector<SummaryQuantity> quantities;
  for (int s = 0; s < study.summaries_size(); ++s) {
    const v1::Summary& summary = study.summaries(s);
    switch (summary.kind_case()) {
      case v1::Summary::kReductionRatio:
        for (int p = 0; p < summary.reduction_ratio().x_prime_over_lambda_min_size(); ++p) {
          quantities.push_back(
              {position_name(summary.name(), summary.reduction_ratio().x_prime_over_lambda_min(p)),
               "1", s, p});
        }
        break;
      case v1::Summary::kPeakDisplacement:
        quantities.push_back({summary.name(), "m", s, -1});
        break;
      case v1::Summary::kArrivalTime:
        quantities.push_back({summary.name(), "s", s, -1});
        break;
      case v1::Summary::kEnergyTotal:
        quantities.push_back({summary.name(), "J", s, -1});
        break;
      case v1::Summary::kBrokenBars:
        quantities.push_back({summary.name(), "1", s, -1});
        break;
      case v1::Summary::KIND_NOT_SET:
        break;
    }
  }
  return quantities;
}

std::vector<FieldViolation> check_summaries(const v1::Study& study) {
  std::vector<FieldViolation> violations;
  std::set<std::string> names;
  for (int s = 0; s < study.summaries_size(); ++s) {
    const v1::Summary& summary = study.summaries(s);
    const std::string field = "summaries[" + std::to_string(s) + "]";
    if (!valid_name(summary.name())) {
      violations.push_back({field + ".name", "must be [A-Za-z0-9_.-]+ (at most 256 bytes), got \"" +
                                                 summary.name() + "\""});
    }
    switch (summary.kind_case()) {
      case v1::Summary::kPeakDisplacement: {
        const v1::PeakDisplacement& peak = summary.peak_displacement();
        if (peak.line().empty()) {
          violations.push_back({field + ".peak_displacement.line", "must name a line probe"});
        }
        if (peak.has_x_min() && peak.has_x_max() && !(peak.x_min() <= peak.x_max())) {
          violations.push_back({field + ".peak_displacement", "x_min must be <= x_max"});
        }
        break;
      }
      case v1::Summary::kReductionRatio: {
        const v1::ReductionRatio& ratio = summary.reduction_ratio();
        if (ratio.line().empty()) {
          violations.push_back({field + ".reduction_ratio.line", "must name a line probe"});
        }
        if (ratio.x_prime_over_lambda_min_size() == 0) {
          violations.push_back({field + ".reduction_ratio.x_prime_over_lambda_min",
                                "must hold at least one position"});
        }
        for (double x : ratio.x_prime_over_lambda_min()) {
          if (!std::isfinite(x)) {
            violations.push_back(
                {field + ".reduction_ratio.x_prime_over_lambda_min", "positions must be finite"});
          }
        }
        if (!std::isfinite(ratio.origin_x())) {
          violations.push_back({field + ".reduction_ratio.origin_x", "must be finite"});
        }
        if (!study.has_reference()) {
          violations.push_back(
              {field + ".reduction_ratio",
               "a reduction ratio needs the study's reference member (reference)"});
        }
        break;
      }
      case v1::Summary::kArrivalTime:
        if (summary.arrival_time().probe().empty()) {
          violations.push_back({field + ".arrival_time.probe", "must name a point probe"});
        }
        break;
      case v1::Summary::kEnergyTotal:
        if (summary.energy_total().term() == v1::ENERGY_TERM_UNSPECIFIED) {
          violations.push_back({field + ".energy_total.term", "must be set"});
        }
        break;
      case v1::Summary::kBrokenBars: {
        const v1::Box& box = summary.broken_bars().box();
        if (!summary.broken_bars().has_box() || !(box.min().x() <= box.max().x()) ||
            !(box.min().y() <= box.max().y()) || !(box.min().z() <= box.max().z())) {
          violations.push_back({field + ".broken_bars.box", "must be set with min <= max"});
        }
        break;
      }
      case v1::Summary::KIND_NOT_SET:
        violations.push_back({field, "summary " + summary.name() +
                                         " has no kind: set one of "
                                         "peak_displacement, "
                                         "reduction_ratio, "
                                         "arrival_time, energy_total, "
                                         "broken_bars"});
        break;
    }
  }
  for (const SummaryQuantity& quantity : summary_quantities(study)) {
    if (!names.insert(quantity.name).second) {
      violations.push_back({"summaries[" + std::to_string(quantity.summary) + "].name",
                            "the quantity name \"" + quantity.name + "\" is used twice"});
    }
  }
  return violations;
}

}  // namespace ldem
