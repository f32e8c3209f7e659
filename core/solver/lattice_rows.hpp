// SPDX-License-Identifier: Apache-2.0
// Row views of the lattice for the row-by-row passes (forces, dilatation):
// displacement rows and bar rows of a family, with a shared zero row
// standing in for rows beyond the box.
#pragma once

#include <array>
#include <vector>

#include "lattice/lattice.hpp"
#include "solver/state.hpp"

namespace ldem {

struct Row {
  const double* x;
  const double* y;
  const double* z;
};

struct Bars {
  const float* k;  // stiffness ratio
  const float* w;  // tension ratio (damage)
};

// Views of the displacement rows with zero rows for neighbours beyond the box.
class RowAccess {
 public:
  RowAccess(const Lattice& lattice, const std::array<AlignedVector<double>, 3>& corner_u,
            const std::array<AlignedVector<double>, 3>& centre_u, const BarDamageState& damage)
      : lat_(lattice),
        g_(lattice.grid),
        cu_(corner_u),
        zu_(centre_u),
        damage_(damage),
        zero_u_(g_.row_stride + 8, 0.0),
        zero_k_(g_.row_stride + 8, 0.0f),
        zeros_(zero_u_.data()) {}

  // Row pointers point at slot 0 (the ghost before node 0).
  Row corner(long j, long k) const {
    if (j < 0 || k < 0 || j > long(g_.ny) || k > long(g_.nz)) return {zeros_, zeros_, zeros_};
    const std::size_t o = g_.corner_row(j, k) * g_.row_stride;
    return {cu_[0].data() + o, cu_[1].data() + o, cu_[2].data() + o};
  }
  Row centre(long j, long k) const {
    if (j < 0 || k < 0 || j >= long(g_.ny) || k >= long(g_.nz)) return {zeros_, zeros_, zeros_};
    const std::size_t o = g_.centre_row(j, k) * g_.row_stride;
    return {zu_[0].data() + o, zu_[1].data() + o, zu_[2].data() + o};
  }
  // A per-slot array of node values (corner or centre), at slot 0 of the row.
  const double* corner_scalar(const AlignedVector<double>& a, long j, long k) const {
    if (j < 0 || k < 0 || j > long(g_.ny) || k > long(g_.nz)) return zeros_;
    return a.data() + g_.corner_row(j, k) * g_.row_stride;
  }
  const double* centre_scalar(const AlignedVector<double>& a, long j, long k) const {
    if (j < 0 || k < 0 || j >= long(g_.ny) || k >= long(g_.nz)) return zeros_;
    return a.data() + g_.centre_row(j, k) * g_.row_stride;
  }
  // The bars of a family starting in a row: stiffness ratios and, with
  // damage, tension ratios, both at slot 0.
  Bars corner_bars(int family, long j, long k) const {
    if (j < 0 || k < 0 || j > long(g_.ny) || k > long(g_.nz)) return {zero_floats(), zero_floats()};
    const std::size_t o = g_.corner_row(j, k) * g_.row_stride;
    return {lat_.stiffness[family].data() + o, tension_ratio(family, o)};
  }
  Bars centre_bars(int family, long j, long k) const {
    if (j < 0 || k < 0 || j >= long(g_.ny) || k >= long(g_.nz))
      return {zero_floats(), zero_floats()};
    const std::size_t o = g_.centre_row(j, k) * g_.row_stride;
    return {lat_.stiffness[family].data() + o, tension_ratio(family, o)};
  }

 private:
  const float* zero_floats() const { return zero_k_.data(); }
  const float* tension_ratio(int family, std::size_t offset) const {
    return damage_.enabled() ? damage_.tension_ratio[family].data() + offset : zero_floats();
  }
  const Lattice& lat_;
  const LatticeGrid& g_;
  const std::array<AlignedVector<double>, 3>& cu_;
  const std::array<AlignedVector<double>, 3>& zu_;
  const BarDamageState& damage_;
  std::vector<double> zero_u_;  // the displacement of nodes beyond the box
  std::vector<float> zero_k_;   // the stiffness of bars beyond the box
  const double* zeros_;
};

inline Row shift(Row r, long offset) { return {r.x + offset, r.y + offset, r.z + offset}; }

// One bar family seen from a row of nodes: element i of `k`, `w` and `b`
// belong to the bar of node i and its other end.
// With the dilatation term, `q` is the bar load of the other end (else null).
struct Ends {
  const float* k;
  const float* w;
  Row b;
  double k_reference;
  const double* q = nullptr;
};

inline Ends ends(Bars bars, long offset, Row b, double k_reference) {
  return {bars.k + offset, bars.w + offset, b, k_reference};
}

/// The 8 diagonals of the corner nodes of row (j, k): corner (i,j,k) is end D
/// of the diagonal from centre (i-ox, j-oy, k-oz), and from the corner the bar
/// points to that centre: (1 - 2 o) h per axis. With `loads`, each end also
/// sees the centre's bar load.
inline void corner_diagonals(const Lattice& lat, const RowAccess& rows, long j, long k,
                             const AlignedVector<double>* centre_loads, Ends (&d)[8]) {
  for (int D = 0; D < 8; ++D) {
    const int ox = D & 1, oy = (D >> 1) & 1, oz = (D >> 2) & 1;
    d[D] =
        ends(rows.centre_bars(kDiagonal0 + D, j - oy, k - oz), 1 - ox,
             shift(rows.centre(j - oy, k - oz), 1 - ox), lat.reference_stiffness[kDiagonal0 + D]);
    if (centre_loads) d[D].q = rows.centre_scalar(*centre_loads, j - oy, k - oz) + 1 - ox;
  }
}

/// The 8 diagonals of the centre nodes of row (j, k): D from centre (i,j,k)
/// to corner (i+ox, j+oy, k+oz), the bar vector (2 o - 1) h.
inline void centre_diagonals(const Lattice& lat, const RowAccess& rows, long j, long k,
                             const AlignedVector<double>* corner_loads, Ends (&d)[8]) {
  for (int D = 0; D < 8; ++D) {
    const int ox = D & 1, oy = (D >> 1) & 1, oz = (D >> 2) & 1;
    d[D] =
        ends(rows.centre_bars(kDiagonal0 + D, j, k), 1, shift(rows.corner(j + oy, k + oz), 1 + ox),
             lat.reference_stiffness[kDiagonal0 + D]);
    if (corner_loads) d[D].q = rows.corner_scalar(*corner_loads, j + oy, k + oz) + 1 + ox;
  }
}

}  // namespace ldem
