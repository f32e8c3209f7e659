// SPDX-License-Identifier: Apache-2.0
// What the scenario's section converters share (model/validate.cpp runs
// them): the model being built, the violations sink with its field checks,
// and what one section learns that a later one needs. Internal to model/.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/status.hpp"
#include "ldem/v1/scenario.pb.h"
#include "model/field_text.hpp"
#include "model/model.hpp"

namespace ldem {

Vec3 to_vec(const v1::Vec3& v);
Box to_box(const v1::Box& b);
bool is_finite(const Vec3& v);
/// Non-empty and only [A-Za-z0-9_-] (and '.' with allow_dot).
bool is_identifier(std::string_view s, bool allow_dot);

/// The inclusive range [first, last] of indices along each axis; empty when
/// first > last on any axis.
struct CellRange {
  std::array<std::pair<std::int64_t, std::int64_t>, 3> axis;
  bool empty() const;
};
/// Whether each material is the material of some (not removed) cell.
std::vector<bool> used_materials(const Model& model);
/// Cells whose centres lie in the box (inclusive, 1e-9 L tolerance).
CellRange cells_in(const DomainModel& d, const Box& b);
/// Whether the box holds any node (corner or centre), as assemble() tests them.
bool box_holds_node(const DomainModel& d, const Box& b);

/// One validation in progress: every check records a FieldViolation and
/// carries on, so that a user sees all the problems of a file at once.
struct Conversion {
  explicit Conversion(const v1::Scenario& scenario) : s(scenario) {}

  const v1::Scenario& s;
  Model model;
  std::vector<FieldViolation> violations;
  bool domain_ok = false;                               // the domain converted without a problem
  bool end_time_ok = false;                             // so did the end time
  double stages_total = 0;                              // s: the sum of the stages' durations
  std::map<std::string, std::uint16_t> material_index;  // name -> index, first use

  void add(std::string field, std::string reason) {
    violations.push_back({std::move(field), std::move(reason)});
  }
  void warn(std::string warning) { model.report.warnings.push_back(std::move(warning)); }

  // Each check adds a violation naming `field` and returns false when v fails it.
  bool finite_value(const std::string& field, double v);
  bool positive(const std::string& field, double v);
  bool non_negative(const std::string& field, double v);
  bool finite_point(const std::string& field, const Vec3& p);
  /// At most `max` bytes.
  bool short_text(const std::string& field, const std::string& text, std::size_t max);
  /// Finite, and min <= max on every axis.
  bool ordered_box(const std::string& field, const Box& b);
  /// Finite and inside the domain box (1e-9 L tolerance); not judged when the
  /// domain itself is invalid.
  bool inside_domain(const std::string& field, const Vec3& p);
  std::optional<Axis> axis(const std::string& field, v1::Axis a);
  /// The index of the material `name` names; a violation listing the known
  /// materials when none does.
  std::optional<std::uint16_t> material_ref(const std::string& field, const std::string& name);
};

// The section converters, in the order validate() runs them (later ones read
// what earlier ones converted).
void convert_name(Conversion& c);
void convert_domain(Conversion& c);
void convert_materials(Conversion& c);
void convert_damping(Conversion& c);  // after the materials
void convert_regions(Conversion& c);  // after the domain and materials
void convert_boundaries(Conversion& c);
void convert_excitations(Conversion& c);      // after the domain
void convert_constraints(Conversion& c);      // after the domain
void convert_time(Conversion& c);             // after the excitations (the stages)
void convert_outputs(Conversion& c);          // after the time
void convert_absorbing_layer(Conversion& c);  // after the faces and excitations
/// Warnings about pressures on faces that cannot move along their normal.
void warn_idle_pressures(Conversion& c);
/// The derived counts, memory estimate, damage constants, wavelengths and
/// their warnings of a model that passed every check (model/derive_report.cpp).
void derive_report(Conversion& c);
/// Warnings about valid but implausible values: materials outside the ranges
/// of ground and structures, loads beyond small strains or far beyond the
/// ground's strength, probes no wave reaches by end_time or inside the
/// absorbing layer, a layer that takes much of the domain
/// (model/plausibility.cpp). After derive_report().
void warn_implausible(Conversion& c);

}  // namespace ldem
