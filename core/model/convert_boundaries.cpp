// SPDX-License-Identifier: Apache-2.0
// The scenario's boundaries (face kinds and the absorbing layer in front of
// the absorbing faces) and constraints: what holds the body.
#include "model/conversion.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <variant>

#include "lattice/absorbing_layer.hpp"

namespace ldem {

void convert_boundaries(Conversion& c) {
  const v1::Boundaries& b = c.s.boundaries();
  const std::array<v1::BoundaryKind, 6> kinds{b.x_min(), b.x_max(), b.y_min(),
                                              b.y_max(), b.z_min(), b.z_max()};
  for (int f = 0; f < 6; ++f) {
    const std::string path = std::string("boundaries.") + face_name(static_cast<Face>(f));
    switch (kinds[f]) {
      case v1::BOUNDARY_KIND_FREE:
        c.model.faces[f] = BoundaryKind::Free;
        break;
      case v1::BOUNDARY_KIND_FIXED:
        c.model.faces[f] = BoundaryKind::Fixed;
        break;
      case v1::BOUNDARY_KIND_SYMMETRY:
        c.model.faces[f] = BoundaryKind::Symmetry;
        break;
      case v1::BOUNDARY_KIND_ABSORBING:
        c.model.faces[f] = BoundaryKind::Absorbing;
        break;
      case v1::BOUNDARY_KIND_UNSPECIFIED:
        c.add(path,
              "must be set (BOUNDARY_KIND_FREE, _FIXED, _SYMMETRY or _ABSORBING), got "
              "BOUNDARY_KIND_UNSPECIFIED");
        break;
      default:
        c.add(path, "unknown boundary kind value " + std::to_string(static_cast<int>(kinds[f])));
    }
  }
}

// After the domain, faces and excitations: the default needs f_d.
void convert_absorbing_layer(Conversion& c) {
  bool any_absorbing = false;
  for (BoundaryKind kind : c.model.faces) any_absorbing |= kind == BoundaryKind::Absorbing;
  const std::string path = "boundaries.absorbing_layer";
  double f_d = 0;  // the lowest dominant frequency of the excitations
  for (const ExcitationModel& e : c.model.excitations) {
    double f = 0;
    if (const auto* sine = std::get_if<SineBurst>(&e.time_function.kind())) f = sine->frequency;
    if (const auto* ricker = std::get_if<Ricker>(&e.time_function.kind())) {
      f = ricker->peak_frequency;
    }
    if (f > 0 && (f_d == 0 || f < f_d)) f_d = f;
  }
  const MaterialModel* ground =
      c.model.materials.empty() ? nullptr : &c.model.materials[c.model.ground_material];
  AbsorbingLayerModel layer;
  bool defaulted = false;
  if (c.s.boundaries().has_absorbing_layer()) {
    const v1::AbsorbingLayer& a = c.s.boundaries().absorbing_layer();
    bool ok = c.finite_value(path + ".thickness", a.thickness()) &&
              c.finite_value(path + ".peak_damping", a.peak_damping()) &&
              c.finite_value(path + ".exponent", a.exponent());
    if (!ok) return;
    if (a.thickness() < 0) c.add(path + ".thickness", "must be >= 0, got " + num(a.thickness()));
    if (a.peak_damping() < 0) {
      c.add(path + ".peak_damping", "must be >= 0, got " + num(a.peak_damping()));
    }
    if (a.exponent() < 0) c.add(path + ".exponent", "must be >= 0, got " + num(a.exponent()));
    layer.thickness = std::max(a.thickness(), 0.0);
    layer.peak_damping = a.peak_damping();
    layer.exponent = a.exponent() > 0 ? a.exponent() : 2;
    if (layer.thickness > 0 && layer.peak_damping == 0) {
      if (f_d > 0) {
        layer.peak_damping = 6 * f_d;
      } else {
        c.add(path + ".peak_damping",
              "must be set: no excitation has a sine burst or Ricker wavelet to derive it from");
      }
    }
  } else if (any_absorbing) {
    if (f_d > 0 && ground != nullptr && ground->p_wave_speed() > 0) {
      layer = default_absorbing_layer(*ground, f_d);
      defaulted = true;
    } else {
      c.warn(
          "absorbing faces without an absorbing layer: no excitation has a sine burst or "
          "Ricker wavelet to size the default layer from, so only the dashpots absorb "
          "(about 5 % of a P wave's amplitude is reflected); set boundaries.absorbing_layer");
    }
  }
  if (!any_absorbing || !(layer.thickness > 0) || !c.domain_ok) {
    c.model.absorbing_layer = any_absorbing ? layer : AbsorbingLayerModel{};
    return;
  }
  const Vec3 extent = c.model.domain.extent();
  for (int f = 0; f < 6; ++f) {
    if (c.model.faces[f] != BoundaryKind::Absorbing) continue;
    const double half = extent[face_axis(static_cast<Face>(f))] / 2;
    if (layer.thickness <= half) continue;
    if (defaulted) {
      // A domain this small next to the wavelength is a test model, not a
      // half-space: the clipped layer still absorbs more than the dashpots alone.
      layer.thickness = half;
    } else {
      c.add(path + ".thickness", "must not exceed half the domain along the normal of boundaries." +
                                     std::string(face_name(static_cast<Face>(f))) + ", " +
                                     num(half) + " m, got " + num(layer.thickness));
      break;
    }
  }
  c.model.absorbing_layer = layer;
}

void convert_constraints(Conversion& c) {
  for (int i = 0; i < c.s.constraints_size(); ++i) {
    const v1::Constraint& given = c.s.constraints(i);
    const std::string path = at("constraints", i);
    ConstraintModel m;
    switch (given.region_case()) {
      case v1::Constraint::kBox: {
        m.box = to_box(given.box());
        if (c.ordered_box(path + ".box", m.box) && c.domain_ok &&
            !box_holds_node(c.model.domain, m.box)) {
          c.add(path + ".box", "contains no node: " + box_text(m.box) + " (the domain is " +
                                   box_text(c.model.domain.box()) + ")");
        }
        break;
      }
      case v1::Constraint::kAllNodes:
        m.all_nodes = given.all_nodes();
        if (!given.all_nodes()) {
          c.add(path + ".all_nodes", "must be true when given (or give a box), got false");
        }
        break;
      case v1::Constraint::REGION_NOT_SET:
        c.add(path + ".region", "must be set: a box or all_nodes: true");
        break;
    }
    m.fixed = {given.fix_x(), given.fix_y(), given.fix_z()};
    if (!given.fix_x() && !given.fix_y() && !given.fix_z()) {
      c.add(path, "fixes no axis: set at least one of fix_x, fix_y, fix_z");
    }
    c.model.constraints.push_back(m);
  }
}

}  // namespace ldem
