// SPDX-License-Identifier: Apache-2.0
// Member summaries from result files, through the readers and analyses the
// single-run commands use.
#include "study/member_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>

#include "analysis/arrival_summary.hpp"
#include "io/compare_results.hpp"
#include "io/result_reader.hpp"

namespace ldem {
namespace {

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

Result<double> peak_displacement(const v1::PeakDisplacement& peak,
                                 const std::filesystem::path& result) {
  Result<LineRecord> line = read_line(result, peak.line());
  if (!line.ok()) return line.status();
  const std::size_t points = line->point_count();
  double largest = 0;
  bool selected = false;
  for (std::size_t p = 0; p < points; ++p) {
    const double x = line->nodes[p].position.x;
    if ((peak.has_x_min() && x < peak.x_min()) || (peak.has_x_max() && x > peak.x_max())) {
      continue;
    }
    selected = true;
    for (std::size_t s = 0; s < line->sample_count(); ++s) {
      const std::array<double, 3>& u = line->displacement[s * points + p];
      double value = 0;
      switch (peak.component()) {
        case v1::DISPLACEMENT_COMPONENT_X:
          value = std::abs(u[0]);
          break;
        case v1::DISPLACEMENT_COMPONENT_Y:
          value = std::abs(u[1]);
          break;
        case v1::DISPLACEMENT_COMPONENT_Z:
          value = std::abs(u[2]);
          break;
        default:
          value = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
          break;
      }
      largest = std::max(largest, value);
    }
  }
  return selected ? largest : kUndefined;
}

Result<double> arrival_time(const v1::ArrivalTime& arrival, const Model& member,
                            const std::filesystem::path& result) {
  Result<ProbeRecord> probe = read_probe(result, arrival.probe());
  if (!probe.ok()) return probe.status();
  const ProbeHistoryView view{probe->name, probe->node.position, probe->time, probe->displacement};
  Result<ArrivalSummary> picked = summarise_arrivals(member, std::span(&view, 1));
  if (!picked.ok()) return picked.status();
  const ProbeArrivals& at = picked->probes.front();
  const std::optional<double>& time =
      arrival.pick() == v1::ARRIVAL_PICK_GROUP_ARRIVAL ? at.group_arrival : at.first_motion;
  return time.value_or(kUndefined);
}

Result<double> energy_total(v1::EnergyTerm term, const std::filesystem::path& result) {
  Result<EnergySeries> energy = read_energy(result);
  if (!energy.ok()) return energy.status();
  const std::vector<double>* series = nullptr;
  switch (term) {
    case v1::ENERGY_TERM_EXTERNAL_WORK:
      series = &energy->external_work;
      break;
    case v1::ENERGY_TERM_DAMPING:
      series = &energy->damping;
      break;
    case v1::ENERGY_TERM_ABSORBED:
      series = &energy->absorbed;
      break;
    case v1::ENERGY_TERM_FRACTURE:
      series = &energy->fracture;
      break;
    case v1::ENERGY_TERM_KINETIC:
      series = &energy->kinetic;
      break;
    case v1::ENERGY_TERM_ELASTIC:
      series = &energy->elastic;
      break;
    default:
      return Status(StatusCode::kInvalidArgument, "energy_total.term must be set");
  }
  return series->empty() ? kUndefined : series->back();
}

Result<double> broken_bars(const v1::Box& box, const std::filesystem::path& result) {
  Result<std::vector<Vec3>> midpoints = read_broken_bar_midpoints(result);
  if (!midpoints.ok()) return midpoints.status();
  const auto inside = [&](const Vec3& m) {
    return m.x >= box.min().x() && m.x <= box.max().x() && m.y >= box.min().y() &&
           m.y <= box.max().y() && m.z >= box.min().z() && m.z <= box.max().z();
  };
  return static_cast<double>(std::count_if(midpoints->begin(), midpoints->end(), inside));
}

/// r_uz at the row nearest `position` (x'/lambda_min); NaN when it has none,
/// lies on the obstacle, or is farther than half a point spacing from it (a
/// position beyond the line).
double ratio_at(const ReductionTable& table, double position) {
  const ReductionRow* nearest = nullptr;
  for (const ReductionRow& row : table.rows) {
    if (nearest == nullptr || std::abs(row.x_prime_over_lambda_min - position) <
                                  std::abs(nearest->x_prime_over_lambda_min - position)) {
      nearest = &row;
    }
  }
  if (nearest == nullptr || nearest->site != PointSite::kClear || !nearest->r_uz) return kUndefined;
  if (table.rows.size() >= 2) {
    const double spacing =
        std::abs(table.rows[1].x_prime_over_lambda_min - table.rows[0].x_prime_over_lambda_min);
    if (std::abs(nearest->x_prime_over_lambda_min - position) > 0.5 * spacing * (1 + 1e-9)) {
      return kUndefined;
    }
  }
  return *nearest->r_uz;
}

}  // namespace

Result<std::vector<double>> summarise_member(const v1::Study& study,
                                             const std::vector<SummaryQuantity>& quantities,
                                             const Model& member,
                                             const std::filesystem::path& result,
                                             const std::filesystem::path& reference) {
  std::vector<double> values;
  values.reserve(quantities.size());
  // A reduction ratio's positions share one table.
  int table_of = -1;
  ReductionTable table;
  for (const SummaryQuantity& quantity : quantities) {
    const v1::Summary& summary = study.summaries(quantity.summary);
    Result<double> value = kUndefined;
    switch (summary.kind_case()) {
      case v1::Summary::kPeakDisplacement:
        value = peak_displacement(summary.peak_displacement(), result);
        break;
      case v1::Summary::kReductionRatio: {
        if (table_of != quantity.summary) {
          CompareRequest request;
          request.baseline = reference;
          request.barrier = result;
          request.line = summary.reduction_ratio().line();
          request.origin_x = summary.reduction_ratio().origin_x();
          Result<ReductionTable> computed = compare_results(request);
          if (!computed.ok()) return computed.status();
          table = std::move(computed).value();
          table_of = quantity.summary;
        }
        value =
            ratio_at(table, summary.reduction_ratio().x_prime_over_lambda_min(quantity.position));
        break;
      }
      case v1::Summary::kArrivalTime:
        value = arrival_time(summary.arrival_time(), member, result);
        break;
      case v1::Summary::kEnergyTotal:
        value = energy_total(summary.energy_total().term(), result);
        break;
      case v1::Summary::kBrokenBars:
        value = broken_bars(summary.broken_bars().box(), result);
        break;
      case v1::Summary::KIND_NOT_SET:
        break;
    }
    if (!value.ok()) return value.status();
    values.push_back(value.value());
  }
  return values;
}

}  // namespace ldem
