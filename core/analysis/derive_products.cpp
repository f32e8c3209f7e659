// SPDX-License-Identifier: Apache-2.0
#include "analysis/derive_products.hpp"

#include <variant>

namespace ldem {
namespace {

const char* load_units(const ExcitationModel& e) {
  if (std::holds_alternative<PrescribedDisplacementTarget>(e.target)) {
    return "m";
  }
  return std::holds_alternative<PointForceTarget>(e.target) ? "N" : "Pa";
}

ExcitationHistory sample_excitation(const ExcitationModel& e, double end_time) {
  ExcitationHistory h;
  h.name = e.name;
  h.units = load_units(e);
  for (std::size_t i = 0; i < kExcitationSamples; ++i) {
    const double t = end_time * double(i) / double(kExcitationSamples - 1);
    h.time.push_back(t);
    h.value.push_back(e.amplitude * e.value(t));
  }
  return h;
}

}  // namespace

DerivedProducts derive_products(const Model& model, const RunRecords& records) {
  DerivedProducts out;
  for (const ExcitationModel& e : model.excitations) {
    out.excitations.push_back(sample_excitation(e, model.end_time));
  }

  if (!records.probes.empty()) {
    std::vector<ProbeHistoryView> views;
    for (const ProbeRecord& p : records.probes) {
      views.push_back({p.name, p.node.position, p.time, p.displacement});
    }
    Result<ArrivalSummary> arrivals = summarise_arrivals(model, views);
    if (arrivals.ok()) {
      out.arrivals = std::move(arrivals).value();
      Result<DirectionAnalysis> direction = direction_speed(*out.arrivals);
      if (direction.ok()) {
        out.direction = std::move(direction).value();
      } else {
        out.notes.push_back(direction.status().message());
      }
    } else {
      out.notes.push_back(arrivals.status().message());
    }
  }

  const MaterialModel& ground = model.materials.at(model.ground_material);
  const FkTheory theory{ground.p_wave_speed(), ground.s_wave_speed(), ground.rayleigh_wave_speed()};
  for (const LineRecord& line : records.lines) {
    if (line.nodes.empty()) {
      continue;
    }
    std::vector<Vec3> positions;
    for (const RecordedNode& n : line.nodes) {
      positions.push_back(n.position);
    }
    const std::vector<double> s =
        arc_lengths(positions, line.nodes.front().requested, line.nodes.back().requested);
    std::vector<double> uz;
    uz.reserve(line.displacement.size());
    for (const auto& u : line.displacement) {
      uz.push_back(u[2]);
    }
    Result<FkMap> map = fk_map(line.name, line.time, s, uz, theory);
    if (map.ok()) {
      out.fk_maps.push_back(std::move(map).value());
    } else {
      out.notes.push_back(map.status().message());
    }
  }
  return out;
}

}  // namespace ldem
