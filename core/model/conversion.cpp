// SPDX-License-Identifier: Apache-2.0
// The shared pieces of the section converters: protobuf geometry, grid index
// ranges and the field checks of Conversion.
#include "model/conversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ldem {
namespace {

// The inclusive index range [first, last] of lattice points origin + L (i + offset),
// 0 <= i < count, that lie in [lo - tol, hi + tol]; empty when first > last.
std::pair<std::int64_t, std::int64_t> index_range(double lo, double hi, double origin, double l,
                                                  double offset, std::int64_t count) {
  const double tol = 1e-9;
  const double a = std::ceil((lo - origin) / l - offset - tol);
  const double b = std::floor((hi - origin) / l - offset + tol);
  const double first = std::clamp(a, 0.0, static_cast<double>(count));
  const double last = std::clamp(b, -1.0, static_cast<double>(count - 1));
  return {static_cast<std::int64_t>(first), static_cast<std::int64_t>(last)};
}

}  // namespace

Vec3 to_vec(const v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }
Box to_box(const v1::Box& b) { return {to_vec(b.min()), to_vec(b.max())}; }

std::vector<bool> used_materials(const Model& model) {
  std::vector<bool> used(model.materials.size(), false);
  for (const std::uint16_t m : model.cell_material) {
    if (m != kRemovedCell) used[m] = true;
  }
  return used;
}

bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool is_identifier(std::string_view s, bool allow_dot) {
  if (s.empty()) {
    return false;
  }
  for (const char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || (allow_dot && c == '.');
    if (!ok) {
      return false;
    }
  }
  return true;
}

bool CellRange::empty() const {
  return std::any_of(axis.begin(), axis.end(), [](const auto& r) { return r.first > r.second; });
}

CellRange cells_in(const DomainModel& d, const Box& b) {
  const std::array<std::int64_t, 3> n{d.nx, d.ny, d.nz};
  CellRange r;
  for (int a = 0; a < 3; ++a) {
    r.axis[a] = index_range(b.min[a], b.max[a], d.origin[a], d.cell_size, 0.5, n[a]);
  }
  return r;
}

bool box_holds_node(const DomainModel& d, const Box& b) {
  const std::array<std::int64_t, 3> n{d.nx, d.ny, d.nz};
  for (const double offset : {0.0, 0.5}) {
    bool all_axes = true;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t count = offset == 0.0 ? n[a] + 1 : n[a];
      const auto [first, last] =
          index_range(b.min[a], b.max[a], d.origin[a], d.cell_size, offset, count);
      all_axes = all_axes && first <= last;
    }
    if (all_axes) {
      return true;
    }
  }
  return false;
}

bool Conversion::finite_value(const std::string& field, double v) {
  if (!std::isfinite(v)) {
    add(field, "must be finite, got " + num(v));
    return false;
  }
  return true;
}

bool Conversion::positive(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v > 0)) {
    add(field, "must be > 0 and finite, got " + num(v));
    return false;
  }
  return true;
}

bool Conversion::short_text(const std::string& field, const std::string& text, std::size_t max) {
  if (text.size() > max) {
    add(field,
        "must be at most " + std::to_string(max) + " bytes, got " + std::to_string(text.size()));
    return false;
  }
  return true;
}

bool Conversion::non_negative(const std::string& field, double v) {
  if (!std::isfinite(v) || !(v >= 0)) {
    add(field, "must be >= 0 and finite, got " + num(v));
    return false;
  }
  return true;
}

bool Conversion::finite_point(const std::string& field, const Vec3& p) {
  if (!is_finite(p)) {
    add(field, "must be finite, got " + vec(p));
    return false;
  }
  return true;
}

bool Conversion::ordered_box(const std::string& field, const Box& b) {
  if (!is_finite(b.min) || !is_finite(b.max)) {
    add(field, "must be finite, got min " + vec(b.min) + ", max " + vec(b.max));
    return false;
  }
  for (int a = 0; a < 3; ++a) {
    if (!(b.min[a] <= b.max[a])) {
      add(field, std::string("min must be <= max on every axis, got ") + kAxisNames[a] + " from " +
                     num(b.min[a]) + " to " + num(b.max[a]));
      return false;
    }
  }
  return true;
}

bool Conversion::inside_domain(const std::string& field, const Vec3& p) {
  if (!finite_point(field, p)) {
    return false;
  }
  if (!domain_ok) {
    return true;
  }
  const Box box = model.domain.box();
  if (!box.contains(p, 1e-9 * model.domain.cell_size)) {
    add(field, "must lie inside the domain " + box_text(box) + ", got " + vec(p));
    return false;
  }
  return true;
}

std::optional<Axis> Conversion::axis(const std::string& field, v1::Axis a) {
  switch (a) {
    case v1::AXIS_X:
      return Axis::X;
    case v1::AXIS_Y:
      return Axis::Y;
    case v1::AXIS_Z:
      return Axis::Z;
    case v1::AXIS_UNSPECIFIED:
      add(field, "must be set (AXIS_X, AXIS_Y or AXIS_Z), got AXIS_UNSPECIFIED");
      return std::nullopt;
    default:
      add(field, "unknown axis value " + std::to_string(static_cast<int>(a)));
      return std::nullopt;
  }
}

std::optional<std::uint16_t> Conversion::material_ref(const std::string& field,
                                                      const std::string& name) {
  if (name.empty()) {
    add(field, "must name a material, got an empty name");
    return std::nullopt;
  }
  const auto it = material_index.find(name);
  if (it == material_index.end()) {
    std::string known;
    for (std::size_t i = 0; i < model.materials.size(); ++i) {
      const std::string& known_name = model.materials[i].name;
      const auto k = material_index.find(known_name);
      if (k != material_index.end() && k->second == i) {
        known += (known.empty() ? "" : ", ") + known_name;
      }
    }
    add(field,
        "names no material: " + quoted(name) +
            (known.empty() ? std::string(" (there are none)") : " (materials: " + known + ")"));
    return std::nullopt;
  }
  return it->second;
}

}  // namespace ldem
