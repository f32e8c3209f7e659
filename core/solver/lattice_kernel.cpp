// SPDX-License-Identifier: Apache-2.0
// Row-by-row gather. For one row of nodes (fixed j, k), each of the 14 bar
// families adds its bar ends to a row force buffer in one branch-free,
// vectorised pass; ghost slots and a shared zero row stand in for bars and
// nodes beyond the box (their stiffness is zero). A bar's force on its two
// ends is computed from exactly negated operands, so Newton's third law holds
// to the bit.
#include "solver/lattice_kernel.hpp"

#include <omp.h>

#include "solver/bar_elongation.hpp"
#include "solver/dilatation.hpp"
#include "solver/family_rows.hpp"
#include "solver/lattice_rows.hpp"

#include <array>
#include <cmath>
#include <initializer_list>
#include <vector>

namespace ldem {
namespace {

// A bar end seen from node A: the bar vector X = (SX, SY, SZ) * h points
// from A to B. Nonlinear: the axial force k (l - L0) along the current bar,
// with l^2 - L0^2 = 2 X.du + du.du so that small strains keep their digits.
// With damage, a bar in tension has the secant stiffness w k (bar_law.hpp);
// the sign test uses operands that are exact negations at the two ends, so
// both ends agree. With kDilatation, q is the sum of the two ends' bar
// loads (dilatation.hpp): the force q d along the current bar (q X linearised).
template <bool kNonlinear, bool kDamage, bool kDilatation, int SX, int SY, int SZ>
inline void add_bar_end(double kb, double w, double h, double l0, double inv_l0_sq, double q,
                        double ax, double ay, double az, double bx, double by, double bz,
                        double& fx, double& fy, double& fz) {
  const double x0 = SX * h, x1 = SY * h, x2 = SZ * h;
  const double dux = bx - ax, duy = by - ay, duz = bz - az;
  if constexpr (kNonlinear) {
    const double dx = x0 + dux, dy = x1 + duy, dz = x2 + duz;
    const double l = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double stretch =
        2.0 * (x0 * dux + x1 * duy + x2 * duz) + (dux * dux + duy * duy + duz * duz);
    if constexpr (kDamage) kb *= stretch > 0 ? w : 1.0;
    double s = kb * stretch / ((l + l0) * l);
    if constexpr (kDilatation) s += q;
    fx += s * dx;
    fy += s * dy;
    fz += s * dz;
  } else {
    const double projection = x0 * dux + x1 * duy + x2 * duz;
    if constexpr (kDamage) kb *= projection > 0 ? w : 1.0;
    double s = kb * projection * inv_l0_sq;
    if constexpr (kDilatation) s += q;
    fx += s * x0;
    fy += s * x1;
    fz += s * x2;
  }
}

// kVol: a diagonal of the dilatation lattice, q_self the node's own bar load;
// an absent bar (zero stiffness) carries none.
template <bool kNL, bool kDmg, int SX, int SY, int SZ, bool kVol = false>
inline void add_end(const Ends& e, std::size_t i, double h, double l0, double ax, double ay,
                    double az, double& fx, double& fy, double& fz, double q_self = 0) {
  add_bar_end<kNL, kDmg, kVol, SX, SY, SZ>(
      e.k_reference * static_cast<double>(e.k[i]), kDmg ? static_cast<double>(e.w[i]) : 1.0, h, l0,
      1.0 / (l0 * l0), kVol ? (e.k[i] != 0.0f ? q_self + e.q[i] : 0.0) : 0.0, ax, ay, az, e.b.x[i],
      e.b.y[i], e.b.z[i], fx, fy, fz);
}

// Forces on the nx + 1 corner nodes of row (j, k), into f[0..nx], in one
// fused pass: the 14 bar ends of each node accumulate in registers.
template <bool kNL, bool kDmg, bool kVol>
void gather_corner_row(const Lattice& lat, const RowAccess& rows, const DilatationLoads* loads,
                       long j, long k, double* __restrict fx, double* __restrict fy,
                       double* __restrict fz) {
  const std::size_t n = lat.grid.nx + 1;
  const double h = 0.5 * lat.cell_size, l = lat.cell_size, ld = std::sqrt(3.0) * h;
  const auto& ref = lat.reference_stiffness;
  const Row row = rows.corner(j, k);
  const Row self = shift(row, 1);
  // Edge bars: +x (own slot), -x (slot of i-1); +y, -y; +z, -z.
  const Bars bx = rows.corner_bars(kEdgeX, j, k);
  const Ends e[6] = {
      ends(bx, 1, shift(row, 2), ref[kEdgeX]),
      ends(bx, 0, row, ref[kEdgeX]),
      ends(rows.corner_bars(kEdgeY, j, k), 1, shift(rows.corner(j + 1, k), 1), ref[kEdgeY]),
      ends(rows.corner_bars(kEdgeY, j - 1, k), 1, shift(rows.corner(j - 1, k), 1), ref[kEdgeY]),
      ends(rows.corner_bars(kEdgeZ, j, k), 1, shift(rows.corner(j, k + 1), 1), ref[kEdgeZ]),
      ends(rows.corner_bars(kEdgeZ, j, k - 1), 1, shift(rows.corner(j, k - 1), 1), ref[kEdgeZ]),
  };
  Ends d[8];
  corner_diagonals(lat, rows, j, k, kVol ? &loads->centre : nullptr, d);
  const double* q = kVol ? rows.corner_scalar(loads->corner, j, k) + 1 : nullptr;
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double ax = self.x[i], ay = self.y[i], az = self.z[i];
    const double qi = kVol ? q[i] : 0.0;
    double gx = 0, gy = 0, gz = 0;
    add_end<kNL, kDmg, 2, 0, 0>(e[0], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, -2, 0, 0>(e[1], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, 2, 0>(e[2], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, -2, 0>(e[3], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, 0, 2>(e[4], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, 0, -2>(e[5], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 1, 1, 1, kVol>(d[0], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, -1, 1, 1, kVol>(d[1], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 1, -1, 1, kVol>(d[2], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, -1, -1, 1, kVol>(d[3], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 1, 1, -1, kVol>(d[4], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, -1, 1, -1, kVol>(d[5], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 1, -1, -1, kVol>(d[6], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, -1, -1, -1, kVol>(d[7], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    fx[i] = gx;
    fy[i] = gy;
    fz[i] = gz;
  }
}

// Forces on the nx centre nodes of row (j, k), into f[0..nx-1].
template <bool kNL, bool kDmg, bool kVol>
void gather_centre_row(const Lattice& lat, const RowAccess& rows, const DilatationLoads* loads,
                       long j, long k, double* __restrict fx, double* __restrict fy,
                       double* __restrict fz) {
  const std::size_t n = lat.grid.nx;
  const double h = 0.5 * lat.cell_size, l = lat.cell_size, ld = std::sqrt(3.0) * h;
  const auto& ref = lat.reference_stiffness;
  const Row row = rows.centre(j, k);
  const Row self = shift(row, 1);
  Ends d[8];
  centre_diagonals(lat, rows, j, k, kVol ? &loads->corner : nullptr, d);
  const double* q = kVol ? rows.centre_scalar(loads->centre, j, k) + 1 : nullptr;
  const Bars bx = rows.centre_bars(kCentreX, j, k);
  const Ends e[6] = {
      ends(bx, 1, shift(row, 2), ref[kCentreX]),
      ends(bx, 0, row, ref[kCentreX]),
      ends(rows.centre_bars(kCentreY, j, k), 1, shift(rows.centre(j + 1, k), 1), ref[kCentreY]),
      ends(rows.centre_bars(kCentreY, j - 1, k), 1, shift(rows.centre(j - 1, k), 1), ref[kCentreY]),
      ends(rows.centre_bars(kCentreZ, j, k), 1, shift(rows.centre(j, k + 1), 1), ref[kCentreZ]),
      ends(rows.centre_bars(kCentreZ, j, k - 1), 1, shift(rows.centre(j, k - 1), 1), ref[kCentreZ]),
  };
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double ax = self.x[i], ay = self.y[i], az = self.z[i];
    const double qi = kVol ? q[i] : 0.0;
    double gx = 0, gy = 0, gz = 0;
    add_end<kNL, kDmg, -1, -1, -1, kVol>(d[0], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 1, -1, -1, kVol>(d[1], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, -1, 1, -1, kVol>(d[2], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 1, 1, -1, kVol>(d[3], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, -1, -1, 1, kVol>(d[4], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 1, -1, 1, kVol>(d[5], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, -1, 1, 1, kVol>(d[6], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 1, 1, 1, kVol>(d[7], i, h, ld, ax, ay, az, gx, gy, gz, qi);
    add_end<kNL, kDmg, 2, 0, 0>(e[0], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, -2, 0, 0>(e[1], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, 2, 0>(e[2], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, -2, 0>(e[3], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, 0, 2>(e[4], i, h, l, ax, ay, az, gx, gy, gz);
    add_end<kNL, kDmg, 0, 0, -2>(e[5], i, h, l, ax, ay, az, gx, gy, gz);
    fx[i] = gx;
    fy[i] = gy;
    fz[i] = gz;
  }
  // Centre bars across symmetry faces, as springs on the normal DOF.
  const std::size_t r = lat.grid.centre_row(j, k);
  double* f[3] = {fx, fy, fz};
  const double* u[3] = {self.x, self.y, self.z};
  for (std::uint32_t m = lat.mirror_spring_row_begin[r]; m < lat.mirror_spring_row_begin[r + 1];
       ++m) {
    const MirrorSpring& spring = lat.mirror_springs[m];
    const std::size_t i = spring.slot - r * lat.grid.row_stride - 1;
    f[spring.axis][i] -= spring.stiffness * u[spring.axis][i];
  }
}

// v^{n+1/2} = a v + b F, u^{n+1} = u + dt v^{n+1/2}; returns sum c dt vbar^2
// of the material's c and, with kLayer, of the absorbing layer's c. Row r's
// DOFs with coefficients of their own (held ones, dashpots) are redone after the sweep,
// from their old velocities kept in `own_v_old`, and their share of the sums
// corrected.
template <bool kLayer>
StepDissipation update_row(std::size_t n, std::size_t r, std::size_t row_stride,
                           const NodeCoefficients& c, NodeState& s, double dt,
                           double* __restrict fx, double* __restrict fy, double* __restrict fz,
                           std::vector<double>& own_v_old) {
  const std::size_t offset = r * row_stride + 1;
  const double* __restrict a = c.a.data() + offset;
  const double* __restrict b = c.b.data() + offset;
  const double* __restrict cdt = c.damping_dt.data() + offset;
  const double* __restrict ldt = kLayer ? c.layer_damping_dt.data() + offset : nullptr;
  double* __restrict vx = s.v[0].data() + offset;
  double* __restrict vy = s.v[1].data() + offset;
  double* __restrict vz = s.v[2].data() + offset;
  const double* __restrict ux = s.u[0].data() + offset;
  const double* __restrict uy = s.u[1].data() + offset;
  const double* __restrict uz = s.u[2].data() + offset;
  double* __restrict nx = s.u_next[0].data() + offset;
  double* __restrict ny = s.u_next[1].data() + offset;
  double* __restrict nz = s.u_next[2].data() + offset;
  double* v[3] = {vx, vy, vz};
  double* f[3] = {fx, fy, fz};
  const std::size_t own_begin = c.own_row_begin[r], own_end = c.own_row_begin[r + 1];
  own_v_old.resize(own_end - own_begin);
  for (std::size_t e = own_begin; e < own_end; ++e) {
    own_v_old[e - own_begin] = v[c.own[e].axis][c.own[e].slot - offset];
  }
  const unsigned held = c.row_held[r];
  const bool held_x = held & 1u, held_y = held & 2u, held_z = held & 4u;
  double dissipated = 0.0, absorbed = 0.0;
#pragma omp simd reduction(+ : dissipated, absorbed)
  for (std::size_t i = 0; i < n; ++i) {
    const double wx = held_x ? 0.0 : a[i] * vx[i] + b[i] * fx[i];
    const double wy = held_y ? 0.0 : a[i] * vy[i] + b[i] * fy[i];
    const double wz = held_z ? 0.0 : a[i] * vz[i] + b[i] * fz[i];
    const double mx = 0.5 * (vx[i] + wx), my = 0.5 * (vy[i] + wy), mz = 0.5 * (vz[i] + wz);
    const double vbar2 = mx * mx + my * my + mz * mz;
    dissipated += cdt[i] * vbar2;
    if constexpr (kLayer) absorbed += ldt[i] * vbar2;
    vx[i] = wx;
    vy[i] = wy;
    vz[i] = wz;
    nx[i] = ux[i] + dt * wx;
    ny[i] = uy[i] + dt * wy;
    nz[i] = uz[i] + dt * wz;
  }
  double* next[3] = {nx, ny, nz};
  const double* u[3] = {ux, uy, uz};
  for (std::size_t e = own_begin; e < own_end; ++e) {
    const NodeCoefficients::DofCoefficients& d = c.own[e];
    const std::size_t i = d.slot - offset;
    const double v_old = own_v_old[e - own_begin];
    const double swept = v[d.axis][i];
    const double w = d.a * v_old + d.b * f[d.axis][i];
    v[d.axis][i] = w;
    next[d.axis][i] = u[d.axis][i] + dt * w;
    const double change = 0.25 * ((v_old + w) * (v_old + w) - (v_old + swept) * (v_old + swept));
    dissipated += cdt[i] * change;
    if constexpr (kLayer) absorbed += ldt[i] * change;
  }
  return {dissipated, absorbed};
}

StepDissipation update_any_row(std::size_t n, std::size_t r, std::size_t row_stride,
                               const NodeCoefficients& c, NodeState& s, double dt, double* fx,
                               double* fy, double* fz, std::vector<double>& own_v_old) {
  return c.layer_damping_dt.empty()
             ? update_row<false>(n, r, row_stride, c, s, dt, fx, fy, fz, own_v_old)
             : update_row<true>(n, r, row_stride, c, s, dt, fx, fy, fz, own_v_old);
}

// Runs `per_row(kind, j, k, row_offset, fx, fy, fz)` over every row of both
// node kinds in parallel, each thread with its own row force buffer.
template <typename PerRow>
void for_each_row(const LatticeGrid& g, PerRow&& per_row) {
  const long corner_rows = long(g.corner_rows());
  const long centre_rows = long(g.centre_rows());
#pragma omp parallel
  {
    std::vector<double> buffer(3 * g.row_stride);
    double* fx = buffer.data();
    double* fy = fx + g.row_stride;
    double* fz = fy + g.row_stride;
#pragma omp for schedule(static) nowait
    for (long r = 0; r < corner_rows; ++r) {
      per_row(NodeKind::Corner, r % (g.ny + 1), r / (g.ny + 1), r, fx, fy, fz);
    }
#pragma omp for schedule(static)
    for (long r = 0; r < centre_rows; ++r) {
      per_row(NodeKind::Centre, r % g.ny, r / g.ny, r, fx, fy, fz);
    }
  }
}

template <bool kNL, bool kDmg, bool kVol>
void gather_row(const Lattice& lat, const RowAccess& rows, const DilatationLoads* loads,
                NodeKind kind, long j, long k, double* fx, double* fy, double* fz) {
  if (kind == NodeKind::Corner) {
    gather_corner_row<kNL, kDmg, kVol>(lat, rows, loads, j, k, fx, fy, fz);
  } else {
    gather_centre_row<kNL, kDmg, kVol>(lat, rows, loads, j, k, fx, fy, fz);
  }
}

// With kVol the bar loads of state.u are computed first, into `loads`.
template <bool kNL, bool kDmg, bool kVol>
StepDissipation integrate_step_impl(const Lattice& lat, const NodeCoefficients& cc,
                                    const NodeCoefficients& zc, State& state, double dt,
                                    DilatationLoads& loads) {
  const LatticeGrid& g = lat.grid;
  if constexpr (kVol) {
    dilatation_loads(lat, state, kNL ? Geometry::Nonlinear : Geometry::Linearised, loads);
  }
  const RowAccess rows(lat, state.corners.u, state.centres.u, state.damage);
  // One partial sum per row, added in row order afterwards: the same bits
  // whatever the thread count.
  std::vector<StepDissipation> corner_sums(g.corner_rows()), centre_sums(g.centre_rows());
  for_each_row(g, [&](NodeKind kind, long j, long k, long r, double* fx, double* fy, double* fz) {
    gather_row<kNL, kDmg, kVol>(lat, rows, &loads, kind, j, k, fx, fy, fz);
    thread_local std::vector<double> own_v_old;  // scratch of update_row
    if (kind == NodeKind::Corner) {
      corner_sums[r] = update_any_row(g.nx + 1, std::size_t(r), g.row_stride, cc, state.corners, dt,
                                      fx, fy, fz, own_v_old);
    } else {
      centre_sums[r] = update_any_row(g.nx, std::size_t(r), g.row_stride, zc, state.centres, dt, fx,
                                      fy, fz, own_v_old);
    }
  });
  StepDissipation total;
  for (const std::vector<StepDissipation>* sums : {&corner_sums, &centre_sums}) {
    for (const StepDissipation& s : *sums) {
      total.damping += s.damping;
      total.absorbed += s.absorbed;
    }
  }
  return total;
}

template <bool kNL, bool kDmg, bool kVol>
void internal_forces_impl(const Lattice& lat, const State& state, ForceField& cf, ForceField& zf) {
  const LatticeGrid& g = lat.grid;
  for (int a = 0; a < 3; ++a) {
    cf[a].assign(g.corner_slots(), 0.0);
    zf[a].assign(g.centre_slots(), 0.0);
  }
  DilatationLoads loads;
  if constexpr (kVol) {
    dilatation_loads(lat, state, kNL ? Geometry::Nonlinear : Geometry::Linearised, loads);
  }
  const RowAccess rows(lat, state.corners.u, state.centres.u, state.damage);
  for_each_row(g, [&](NodeKind kind, long j, long k, long r, double* fx, double* fy, double* fz) {
    gather_row<kNL, kDmg, kVol>(lat, rows, &loads, kind, j, k, fx, fy, fz);
    ForceField& out = kind == NodeKind::Corner ? cf : zf;
    const std::size_t n = kind == NodeKind::Corner ? g.nx + 1 : g.nx;
    const std::size_t offset = std::size_t(r) * g.row_stride + 1;
    for (std::size_t i = 0; i < n; ++i) {
      out[0][offset + i] = fx[i];
      out[1][offset + i] = fy[i];
      out[2][offset + i] = fz[i];
    }
  });
}

// Sum over the bars of one family in one row of k e(u) e(w) / 2 (w = u, or
// u^{n+1} for the mixed energy), bars counted once at their start node.
// e(u) e(w) is one division: (n_u n_w) / (d_u d_w).
template <bool kNL, bool kMixed, bool kDamaged>
double family_row_energy(const Lattice& lat, int family, long r, const State& state) {
  const LatticeGrid& g = lat.grid;
  const NodeState& from = family_starts_at_corner(family) ? state.corners : state.centres;
  const NodeState& to = family_ends_at_corner(family) ? state.corners : state.centres;
  const Vec3 x = lat.bar_vector(family);
  const double l0 = std::sqrt(x.x * x.x + x.y * x.y + x.z * x.z);
  const FamilyRow row = family_row(g, family, r);
  const std::size_t s0 = row.start, e0 = row.end, n = row.count;
  const auto& w_from = kMixed ? from.u_next : from.u;
  const auto& w_to = kMixed ? to.u_next : to.u;
  const float* __restrict k_bar = lat.stiffness[family].data() + s0;
  const float* __restrict ratio = kDamaged ? state.damage.tension_ratio[family].data() + s0 : k_bar;
  const double* __restrict ax = from.u[0].data() + s0;
  const double* __restrict ay = from.u[1].data() + s0;
  const double* __restrict az = from.u[2].data() + s0;
  const double* __restrict bx = to.u[0].data() + e0;
  const double* __restrict by = to.u[1].data() + e0;
  const double* __restrict bz = to.u[2].data() + e0;
  const double* __restrict cx = w_from[0].data() + s0;
  const double* __restrict cy = w_from[1].data() + s0;
  const double* __restrict cz = w_from[2].data() + s0;
  const double* __restrict dx = w_to[0].data() + e0;
  const double* __restrict dy = w_to[1].data() + e0;
  const double* __restrict dz = w_to[2].data() + e0;
  double sum = 0.0;
  // Slots without a bar have zero stiffness and finite (ghost) displacements.
#pragma omp simd reduction(+ : sum)
  for (std::size_t i = 0; i < n; ++i) {
    const ElongationParts e_u =
        elongation_parts<kNL>(x.x, x.y, x.z, l0, bx[i] - ax[i], by[i] - ay[i], bz[i] - az[i]);
    const ElongationParts e_w = kMixed ? elongation_parts<kNL>(x.x, x.y, x.z, l0, dx[i] - cx[i],
                                                               dy[i] - cy[i], dz[i] - cz[i])
                                       : e_u;
    // With damage, the secant stiffness of the force the step used (tension at u).
    const double w = kDamaged && e_u.numerator > 0 ? double(ratio[i]) : 1.0;
    sum += double(k_bar[i]) * w * (e_u.numerator * e_w.numerator) /
           (e_u.denominator * e_w.denominator);
  }
  return 0.5 * lat.reference_stiffness[family] * sum;
}

template <bool kNL, bool kMixed, bool kDamaged>
double lattice_bar_energy(const Lattice& lat, const State& state) {
  const LatticeGrid& g = lat.grid;
  std::array<std::vector<double>, kBarFamilyCount> sums;
  for (int f = 0; f < kBarFamilyCount; ++f) sums[f].assign(family_row_count(g, f), 0.0);
  // Row by row of start nodes, every family that starts there, in one
  // parallel region; summed per family in row order afterwards (the same
  // bits for any thread count).
  const long corner_rows = family_row_count(g, kEdgeX), centre_rows = family_row_count(g, kCentreX);
#pragma omp parallel
  {
#pragma omp for schedule(static) nowait
    for (long r = 0; r < corner_rows; ++r) {
      for (int f = kEdgeX; f <= kEdgeZ; ++f) {
        sums[f][r] = family_row_energy<kNL, kMixed, kDamaged>(lat, f, r, state);
      }
    }
#pragma omp for schedule(static) nowait
    for (long r = 0; r < centre_rows; ++r) {
      for (int f = kEdgeZ + 1; f < kBarFamilyCount; ++f) {
        sums[f][r] = family_row_energy<kNL, kMixed, kDamaged>(lat, f, r, state);
      }
    }
  }
  double total = 0.0;
  for (const std::vector<double>& family : sums) {
    double sum = 0.0;
    for (double s : family) sum += s;
    total += sum;
  }
  return total;
}

template <bool kNL>
double bar_energy(const Lattice& lat, const State& state, bool mixed) {
  const bool damaged = state.damage.enabled();
  if (mixed) {
    return damaged ? lattice_bar_energy<kNL, true, true>(lat, state)
                   : lattice_bar_energy<kNL, true, false>(lat, state);
  }
  return damaged ? lattice_bar_energy<kNL, false, true>(lat, state)
                 : lattice_bar_energy<kNL, false, false>(lat, state);
}

// The 8 instantiations: geometry x damage x dilatation.
template <bool kNL, bool kDmg>
StepDissipation integrate_step_with(const Lattice& lattice, const NodeCoefficients& cc,
                                    const NodeCoefficients& zc, State& state, double dt,
                                    DilatationLoads& loads) {
  return lattice.has_dilatation()
             ? integrate_step_impl<kNL, kDmg, true>(lattice, cc, zc, state, dt, loads)
             : integrate_step_impl<kNL, kDmg, false>(lattice, cc, zc, state, dt, loads);
}

template <bool kNL, bool kDmg>
void internal_forces_with(const Lattice& lattice, const State& state, ForceField& cf,
                          ForceField& zf) {
  lattice.has_dilatation() ? internal_forces_impl<kNL, kDmg, true>(lattice, state, cf, zf)
                           : internal_forces_impl<kNL, kDmg, false>(lattice, state, cf, zf);
}

}  // namespace

StepDissipation integrate_step(const Lattice& lattice, const NodeCoefficients& corner_coefficients,
                               const NodeCoefficients& centre_coefficients, State& state, double dt,
                               Geometry geometry, DilatationLoads& loads) {
  const bool nl = geometry == Geometry::Nonlinear, damage = state.damage.enabled();
  const auto& cc = corner_coefficients;
  const auto& zc = centre_coefficients;
  if (damage) {
    return nl ? integrate_step_with<true, true>(lattice, cc, zc, state, dt, loads)
              : integrate_step_with<false, true>(lattice, cc, zc, state, dt, loads);
  }
  return nl ? integrate_step_with<true, false>(lattice, cc, zc, state, dt, loads)
            : integrate_step_with<false, false>(lattice, cc, zc, state, dt, loads);
}

void internal_forces(const Lattice& lattice, const State& state, Geometry geometry,
                     ForceField& corner_forces, ForceField& centre_forces) {
  const bool nl = geometry == Geometry::Nonlinear;
  if (state.damage.enabled()) {
    nl ? internal_forces_with<true, true>(lattice, state, corner_forces, centre_forces)
       : internal_forces_with<false, true>(lattice, state, corner_forces, centre_forces);
  } else {
    nl ? internal_forces_with<true, false>(lattice, state, corner_forces, centre_forces)
       : internal_forces_with<false, false>(lattice, state, corner_forces, centre_forces);
  }
}

double elastic_energy(const Lattice& lattice, const State& state, Geometry geometry, bool mixed) {
  double total = 0.0;
  for (const MirrorSpring& m : lattice.mirror_springs) {
    const double u = state.centres.u[m.axis][m.slot];
    total += 0.5 * m.stiffness * u * (mixed ? state.centres.u_next[m.axis][m.slot] : u);
  }
  total += geometry == Geometry::Nonlinear ? bar_energy<true>(lattice, state, mixed)
                                           : bar_energy<false>(lattice, state, mixed);
  return total + dilatation_energy(lattice, state, geometry, mixed);
}

}  // namespace ldem
