// SPDX-License-Identifier: Apache-2.0
// Bars of one family, row by row, each bar once at its start node: the loop
// shape of every per-bar pass (energy, damage).
#pragma once

#include <cstddef>

#include "lattice/lattice.hpp"

namespace ldem {

/// One row of a family's bars: bar i starts at slot start + i and ends at slot
/// end + i of the end node kind, for i < count.
struct FamilyRow {
  std::size_t start = 0, end = 0, count = 0;
};

inline bool family_starts_at_corner(int family) { return family <= kEdgeZ; }
inline bool family_ends_at_corner(int family) { return family <= kEdgeZ || family >= kDiagonal0; }
inline long family_row_count(const LatticeGrid& g, int family) {
  return long(family_starts_at_corner(family) ? g.corner_rows() : g.centre_rows());
}

/// Row r of the family's start nodes; count 0 when the end row lies beyond the
/// box (those slots hold no bars).
inline FamilyRow family_row(const LatticeGrid& g, int family, long r) {
  const bool from_corner = family_starts_at_corner(family);
  const bool to_corner = family_ends_at_corner(family);
  const long row_len = from_corner ? long(g.ny) + 1 : long(g.ny);
  const long j = r % row_len, k = r / row_len;
  long ej = j, ek = k, ei = 0;
  if (family == kEdgeX || family == kCentreX) ei = 1;
  if (family == kEdgeY || family == kCentreY) ej += 1;
  if (family == kEdgeZ || family == kCentreZ) ek += 1;
  if (family >= kDiagonal0) {
    const int d = family - kDiagonal0;
    ei = d & 1;
    ej += (d >> 1) & 1;
    ek += (d >> 2) & 1;
  }
  const bool end_row_exists =
      to_corner ? (ej <= long(g.ny) && ek <= long(g.nz)) : (ej < long(g.ny) && ek < long(g.nz));
  if (!end_row_exists) return {};
  FamilyRow row;
  row.start = std::size_t(r) * g.row_stride + 1;
  row.end = (to_corner ? g.corner_row(ej, ek) : g.centre_row(ej, ek)) * g.row_stride + 1 + ei;
  row.count = from_corner ? g.nx + 1 : g.nx;
  return row;
}

}  // namespace ldem
