// SPDX-License-Identifier: Apache-2.0
// The scenario's name, domain and material regions: the cell grid and each
// cell's material (removed cells included), with the checks on overlaps and
// on the body staying in one piece.
#include "model/conversion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "model/validate.hpp"

namespace ldem {
namespace {

// Later regions override earlier ones (SPEC 2.6); a region that a later
// one covers entirely has no effect, which is a mistake, and a partial
// overlap deserves a word.
void check_region_overlaps(Conversion& c, const std::vector<std::pair<int, CellRange>>& ranges) {
  for (std::size_t a = 0; a < ranges.size(); ++a) {
    for (std::size_t b = a + 1; b < ranges.size(); ++b) {
      const CellRange& x = ranges[a].second;
      const CellRange& y = ranges[b].second;
      bool overlap = true, covered = true;
      for (int axis = 0; axis < 3; ++axis) {
        const auto [x0, x1] = x.axis[axis];
        const auto [y0, y1] = y.axis[axis];
        overlap = overlap && std::max(x0, y0) <= std::min(x1, y1);
        covered = covered && y0 <= x0 && x1 <= y1;
      }
      const std::string first = at("regions", ranges[a].first);
      const std::string later = at("regions", ranges[b].first);
      if (covered) {
        c.add(first + ".box", "has no effect: every cell it selects is overridden by " + later);
      } else if (overlap) {
        c.warn(first + " and " + later + " overlap; " + later + " wins where they do");
      }
    }
  }
}

// Removed cells must leave one body: cells sharing a face, an edge or a
// corner share nodes, so the body's pieces are the 26-connected components
// of the remaining cells. A piece cut off (e.g. the load patch isolated by
// a trench) is almost certainly a mistake in the regions.
void check_body_connected(Conversion& c) {
  const DomainModel& d = c.model.domain;
  const std::size_t cells = c.model.cell_material.size();
  std::vector<std::int32_t> piece(cells, -1);
  std::int32_t pieces = 0;
  std::vector<std::size_t> stack;
  for (std::size_t start = 0; start < cells; ++start) {
    if (c.model.cell_material[start] == kRemovedCell || piece[start] >= 0) continue;
    piece[start] = pieces;
    stack.push_back(start);
    while (!stack.empty()) {
      const std::size_t cell = stack.back();
      stack.pop_back();
      const std::int64_t ci = std::int64_t(cell % d.nx), cj = std::int64_t((cell / d.nx) % d.ny),
                         ck = std::int64_t(cell / (std::size_t(d.nx) * d.ny));
      for (std::int64_t dk = -1; dk <= 1; ++dk) {
        for (std::int64_t dj = -1; dj <= 1; ++dj) {
          for (std::int64_t di = -1; di <= 1; ++di) {
            const std::int64_t i = ci + di, j = cj + dj, k = ck + dk;
            if (i < 0 || j < 0 || k < 0 || i >= d.nx || j >= d.ny || k >= d.nz) continue;
            const std::size_t n =
                c.model.cell_index(std::uint32_t(i), std::uint32_t(j), std::uint32_t(k));
            if (c.model.cell_material[n] == kRemovedCell || piece[n] >= 0) continue;
            piece[n] = pieces;
            stack.push_back(n);
          }
        }
      }
    }
    ++pieces;
  }
  if (pieces == 0) {
    c.add("regions", "the removed regions remove every cell of the domain");
  } else if (pieces > 1) {
    c.add("regions", "the removed regions cut the body into " + std::to_string(pieces) +
                         " disconnected pieces (a piece with the loads would float free of the " +
                         "rest); make each removed box end inside the body");
  }
}

}  // namespace

void convert_name(Conversion& c) {
  c.model.name = c.s.name();
  c.model.description = c.s.description();
  c.short_text("description", c.s.description(), kMaxDescriptionBytes);
  if (c.s.name().empty()) {
    c.add("name", "must not be empty");
  } else if (c.short_text("name", c.s.name(), kMaxNameBytes) && !is_identifier(c.s.name(), true)) {
    c.add("name", "must match [A-Za-z0-9_.-]+, got " + quoted(c.s.name()));
  }
}

void convert_domain(Conversion& c) {
  const v1::Domain& d = c.s.domain();
  bool ok = true;
  const std::array<std::pair<const char*, std::uint32_t>, 3> cells{
      {{"cells_x", d.cells_x()}, {"cells_y", d.cells_y()}, {"cells_z", d.cells_z()}}};
  for (const auto& [name, count] : cells) {
    if (count < 1) {
      c.add(std::string("domain.") + name, "must be >= 1, got " + std::to_string(count));
      ok = false;
    }
  }
  if (!c.positive("domain.cell_size", d.cell_size())) {
    ok = false;
  } else if (d.cell_size() < kMinCellSize || d.cell_size() > kMaxCellSize) {
    c.add("domain.cell_size", "must be in [" + num(kMinCellSize) + ", " + num(kMaxCellSize) +
                                  "] m (SI units), got " + num(d.cell_size()));
    ok = false;
  }
  ok = c.finite_point("domain.origin", to_vec(d.origin())) && ok;
  DomainModel& m = c.model.domain;
  m.origin = to_vec(d.origin());
  m.nx = d.cells_x();
  m.ny = d.cells_y();
  m.nz = d.cells_z();
  m.cell_size = d.cell_size();
  if (ok) {
    // In double: the products of three 32-bit counts overflow 64 bits.
    const double nx = m.nx, ny = m.ny, nz = m.nz;
    const double nodes = (nx + 1) * (ny + 1) * (nz + 1) + nx * ny * nz;
    const double row_stride = std::floor((nx + 10) / 8) * 8;
    const double slots = ((ny + 1) * (nz + 1) + ny * nz) * row_stride;
    if (nodes >= static_cast<double>(kMaxNodes) || slots >= 4294967296.0) {
      c.add("domain",
            num(nx) + " x " + num(ny) + " x " + num(nz) + " cells make " + num(nodes) +
                " nodes; the lattice holds fewer than 2^31 nodes (and 2^32 storage slots)");
      ok = false;
    } else if (!is_finite(m.box().max)) {
      c.add("domain", "the far corner " + vec(m.box().max) + " is not finite");
      ok = false;
    }
  }
  c.domain_ok = ok;
}

void convert_regions(Conversion& c) {
  const std::optional<std::uint16_t> ground =
      c.material_ref("ground_material", c.s.ground_material());
  bool map_ok = ground.has_value() && c.domain_ok;
  if (ground) {
    c.model.ground_material = *ground;
  }
  std::vector<std::pair<std::uint16_t, CellRange>> assignments;
  std::vector<std::pair<int, CellRange>> ranges;  // region index, its cells
  for (int i = 0; i < c.s.regions_size(); ++i) {
    const v1::MaterialRegion& r = c.s.regions(i);
    const std::string path = at("regions", i);
    std::optional<std::uint16_t> m;
    if (r.removed()) {
      if (!r.material().empty()) {
        c.add(path + ".material",
              "must be empty when removed is true (the cells are removed), got \"" + r.material() +
                  "\"");
      } else {
        m = kRemovedCell;
      }
    } else {
      m = c.material_ref(path + ".material", r.material());
    }
    bool ok = m.has_value();
    if (!r.has_box()) {
      c.add(path + ".box", "must be set");
      ok = false;
    } else if (!c.ordered_box(path + ".box", to_box(r.box()))) {
      ok = false;
    } else if (c.domain_ok) {
      const CellRange cells = cells_in(c.model.domain, to_box(r.box()));
      if (cells.empty()) {
        c.add(path + ".box", "selects no cell: no cell centre lies in " +
                                 box_text(to_box(r.box())) + " (the domain is " +
                                 box_text(c.model.domain.box()) + ")");
        ok = false;
      } else if (m) {
        assignments.emplace_back(*m, cells);
        ranges.emplace_back(i, cells);
      }
    }
    map_ok = map_ok && ok;
  }
  if (!map_ok) {
    return;
  }
  check_region_overlaps(c, ranges);
  const DomainModel& d = c.model.domain;
  c.model.cell_material.assign(static_cast<std::size_t>(d.nx) * d.ny * d.nz,
                               c.model.ground_material);
  for (const auto& [material, cells] : assignments) {  // later regions override
    for (std::int64_t k = cells.axis[2].first; k <= cells.axis[2].second; ++k) {
      for (std::int64_t j = cells.axis[1].first; j <= cells.axis[1].second; ++j) {
        for (std::int64_t i = cells.axis[0].first; i <= cells.axis[0].second; ++i) {
          c.model.cell_material[c.model.cell_index(static_cast<std::uint32_t>(i),
                                                   static_cast<std::uint32_t>(j),
                                                   static_cast<std::uint32_t>(k))] = material;
        }
      }
    }
  }
  if (std::any_of(c.s.regions().begin(), c.s.regions().end(),
                  [](const v1::MaterialRegion& r) { return r.removed(); })) {
    check_body_connected(c);
  }
}

}  // namespace ldem
