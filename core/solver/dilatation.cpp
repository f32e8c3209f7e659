// SPDX-License-Identifier: Apache-2.0
// Row by row like the force kernel: each node sums its own diagonals'
// strains (owner computes), so the bits are the same for any thread count.
#include "solver/dilatation.hpp"

#include <omp.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "solver/lattice_rows.hpp"

namespace ldem {
namespace {

// The sign per axis of diagonal D seen from a corner, (1 - 2 o); a centre sees -1 times it.
constexpr double kCornerSign[8][3] = {{1, 1, 1},  {-1, 1, 1},  {1, -1, 1},  {-1, -1, 1},
                                      {1, 1, -1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, -1}};

struct RowSums {
  std::vector<double> strain;  // sum of the node's diagonal strains
  std::vector<float> ratio;    // smallest tension ratio of its diagonals
};

// Per node i of row (j, k): with kStrains the sum of its diagonals' strains
// at the rows' displacements, with kDmg the smallest tension ratio of them
// (1 otherwise). Absent bars (zero stiffness) take no part.
template <bool kNL, bool kDmg, bool kStrains>
void diagonal_sums(const Lattice& lat, const RowAccess& rows, NodeKind kind, long j, long k,
                   double* __restrict strain_sum, float* __restrict ratio) {
  const bool corner = kind == NodeKind::Corner;
  const std::size_t n = corner ? lat.grid.nx + 1 : lat.grid.nx;
  const double h = 0.5 * lat.cell_size;
  Ends d[8];
  if (corner) {
    corner_diagonals(lat, rows, j, k, nullptr, d);
  } else {
    centre_diagonals(lat, rows, j, k, nullptr, d);
  }
  const Row self = shift(corner ? rows.corner(j, k) : rows.centre(j, k), 1);
  const NodeTable& table = corner ? lat.corners : lat.centres;
  const std::size_t s0 =
      (corner ? lat.grid.corner_row(j, k) : lat.grid.centre_row(j, k)) * lat.grid.row_stride + 1;
  const std::uint8_t* __restrict mask = table.diagonal_mask.data() + s0;
  const double sign = corner ? h : -h;
  // One vectorised sweep of the row per diagonal; the row stays in L1.
  if constexpr (kStrains) std::fill_n(strain_sum, n, 0.0);
  if constexpr (kDmg) std::fill_n(ratio, n, 1.0f);
  for (int D = 0; D < 8; ++D) {
    const float* __restrict tension = d[D].w;
    const double* __restrict bx = d[D].b.x, * __restrict by = d[D].b.y, * __restrict bz = d[D].b.z;
    const double* __restrict ax = self.x, * __restrict ay = self.y, * __restrict az = self.z;
    const double x0 = sign * kCornerSign[D][0], x1 = sign * kCornerSign[D][1],
                 x2 = sign * kCornerSign[D][2];
    if constexpr (kStrains) {
#pragma omp simd
      for (std::size_t i = 0; i < n; ++i) {
        // L_d^2 times the Green strain (l^2 - L_d^2) / (2 L_d^2): X.du + du.du / 2,
        // its linear part X.du when linearised.
        const double dux = bx[i] - ax[i], duy = by[i] - ay[i], duz = bz[i] - az[i];
        double e = x0 * dux + x1 * duy + x2 * duz;
        if constexpr (kNL) e += 0.5 * (dux * dux + duy * duy + duz * duz);
        strain_sum[i] += (mask[i] >> D) & 1u ? e : 0.0;
      }
    }
    if constexpr (kDmg) {
#pragma omp simd
      for (std::size_t i = 0; i < n; ++i) {
        ratio[i] = (mask[i] >> D) & 1u ? std::min(ratio[i], tension[i]) : ratio[i];
      }
    }
  }
  if constexpr (kStrains) {
    const double inv_ld_sq = 1 / (3 * h * h);
    for (std::size_t i = 0; i < n; ++i) strain_sum[i] *= inv_ld_sq;
  }
  if constexpr (!kDmg) std::fill_n(ratio, n, 1.0f);
}

// Runs per_row(kind, j, k, slot of node 0, sums) over every row of both node
// kinds in parallel; returns the per-row results summed in row order.
template <bool kNL, bool kDmg, bool kStrains, typename PerRow>
double over_rows(const Lattice& lat, const RowAccess& rows, PerRow&& per_row) {
  const LatticeGrid& g = lat.grid;
  const long corner_rows = long(g.corner_rows()), total = corner_rows + long(g.centre_rows());
  std::vector<double> partial(std::size_t(total), 0.0);
#pragma omp parallel
  {
    RowSums sums{std::vector<double>(g.row_stride), std::vector<float>(g.row_stride)};
#pragma omp for schedule(static)
    for (long r = 0; r < total; ++r) {
      const bool corner = r < corner_rows;
      const long row = corner ? r : r - corner_rows;
      const long width = corner ? long(g.ny) + 1 : long(g.ny);
      const NodeKind kind = corner ? NodeKind::Corner : NodeKind::Centre;
      diagonal_sums<kNL, kDmg, kStrains>(lat, rows, kind, row % width, row / width,
                                         sums.strain.data(), sums.ratio.data());
      partial[r] = per_row(kind, std::size_t(row) * g.row_stride + 1, sums);
    }
  }
  return std::accumulate(partial.begin(), partial.end(), 0.0);
}

std::size_t row_length(const LatticeGrid& g, NodeKind kind) {
  return kind == NodeKind::Corner ? g.nx + 1 : g.nx;
}

// The diagonal strain sums of the row whose node 0 is at slot s0, at the
// displacements `rows` views (u_next for the mixed forms), into a
// per-thread buffer.
template <bool kNL>
const std::vector<double>& strain_sums_at(const Lattice& lat, const RowAccess& rows, NodeKind kind,
                                          std::size_t s0) {
  const LatticeGrid& g = lat.grid;
  thread_local RowSums sums;
  sums.strain.resize(g.row_stride);
  sums.ratio.resize(g.row_stride);
  const long width = kind == NodeKind::Corner ? long(g.ny) + 1 : long(g.ny);
  const long row = long((s0 - 1) / g.row_stride);
  diagonal_sums<kNL, false, true>(lat, rows, kind, row % width, row / width, sums.strain.data(),
                                  sums.ratio.data());
  return sums.strain;
}

template <bool kNL, bool kDmg>
void loads_impl(const Lattice& lat, const State& state, DilatationLoads& loads) {
  const LatticeGrid& g = lat.grid;
  loads.corner.resize(g.corner_slots(), 0.0);
  loads.centre.resize(g.centre_slots(), 0.0);
  const RowAccess rows(lat, state.corners.u, state.centres.u, state.damage);
  const double inv_ld_sq = 1 / (0.75 * lat.cell_size * lat.cell_size);
  over_rows<kNL, kDmg, true>(lat, rows, [&](NodeKind kind, std::size_t s0, const RowSums& sums) {
    const NodeTable& t = lat.nodes(kind);
    double* __restrict q = (kind == NodeKind::Corner ? loads.corner : loads.centre).data() + s0;
    const double* __restrict w = t.dilatation_weight.data() + s0;
    const double* __restrict kv = t.dilatation_modulus.data() + s0;
    for (std::size_t i = 0; i < row_length(g, kind); ++i) {
      const double theta = w[i] * sums.strain[i];
      const double pressure = kv[i] * (theta > 0 ? double(sums.ratio[i]) * theta : theta);
      q[i] = w[i] * pressure * inv_ld_sq;
    }
    return 0.0;
  });
}

template <bool kNL, bool kDmg>
double energy_impl(const Lattice& lat, const State& state, bool mixed) {
  const LatticeGrid& g = lat.grid;
  const RowAccess rows(lat, state.corners.u, state.centres.u, state.damage);
  const RowAccess next(lat, state.corners.u_next, state.centres.u_next, state.damage);
  return over_rows<kNL, kDmg, true>(
      lat, rows, [&](NodeKind kind, std::size_t s0, const RowSums& sums) {
        const NodeTable& t = lat.nodes(kind);
        const std::size_t n = row_length(g, kind);
        const std::vector<double>& at_next =
            mixed ? strain_sums_at<kNL>(lat, next, kind, s0) : sums.strain;
        double sum = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const double w = t.dilatation_weight[s0 + i];
          const double theta_u = w * sums.strain[i];
          const double theta_w = w * at_next[i];
          const double factor = theta_u > 0 ? double(sums.ratio[i]) : 1.0;
          sum += t.dilatation_modulus[s0 + i] * factor * theta_u * theta_w;
        }
        return 0.5 * sum;
      });
}

template <bool kNL>
double fracture_impl(const Lattice& lat, const State& state, NodeTensionRatios& ratios,
                     bool previous) {
  const LatticeGrid& g = lat.grid;
  const RowAccess rows(lat, state.corners.u, state.centres.u, state.damage);
  const RowAccess prior(lat, state.corners.u_next, state.centres.u_next, state.damage);
  return over_rows<kNL, true, true>(
      lat, rows, [&](NodeKind kind, std::size_t s0, const RowSums& sums) {
        const NodeTable& t = lat.nodes(kind);
        const std::size_t n = row_length(g, kind);
        const std::vector<double>& at_prior =
            previous ? strain_sums_at<kNL>(lat, prior, kind, s0) : sums.strain;
        // This row's own slots: read as before, left as after.
        float* ratio = (kind == NodeKind::Corner ? ratios.corner : ratios.centre).data() + s0;
        double sum = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const double w = t.dilatation_weight[s0 + i];
          const double theta = w * sums.strain[i];
          const double theta_prior = w * at_prior[i];
          const double loss = double(ratio[i]) - double(sums.ratio[i]);
          ratio[i] = sums.ratio[i];
          if (theta > 0 && theta_prior > 0) {
            sum += t.dilatation_modulus[s0 + i] * theta_prior * theta * loss;
          }
        }
        return 0.5 * sum;
      });
}

}  // namespace

void dilatation_loads(const Lattice& lattice, const State& state, Geometry geometry,
                      DilatationLoads& loads) {
  const bool nl = geometry == Geometry::Nonlinear;
  if (state.damage.enabled()) {
    nl ? loads_impl<true, true>(lattice, state, loads)
       : loads_impl<false, true>(lattice, state, loads);
  } else {
    nl ? loads_impl<true, false>(lattice, state, loads)
       : loads_impl<false, false>(lattice, state, loads);
  }
}

double dilatation_energy(const Lattice& lattice, const State& state, Geometry geometry,
                         bool mixed) {
  if (!lattice.has_dilatation()) return 0;
  const bool nl = geometry == Geometry::Nonlinear;
  if (state.damage.enabled()) {
    return nl ? energy_impl<true, true>(lattice, state, mixed)
              : energy_impl<false, true>(lattice, state, mixed);
  }
  return nl ? energy_impl<true, false>(lattice, state, mixed)
            : energy_impl<false, false>(lattice, state, mixed);
}

void node_tension_ratios(const Lattice& lattice, const State& state, NodeTensionRatios& ratios) {
  const LatticeGrid& g = lattice.grid;
  ratios.corner.assign(g.corner_slots(), 1.0f);
  ratios.centre.assign(g.centre_slots(), 1.0f);
  const RowAccess rows(lattice, state.corners.u, state.centres.u, state.damage);
  over_rows<false, true, false>(
      lattice, rows, [&](NodeKind kind, std::size_t s0, const RowSums& sums) {
        float* out = (kind == NodeKind::Corner ? ratios.corner : ratios.centre).data() + s0;
        std::copy_n(sums.ratio.begin(), row_length(g, kind), out);
        return 0.0;
      });
}

double dilatation_fracture(const Lattice& lattice, const State& state, Geometry geometry,
                           NodeTensionRatios& ratios, bool previous_in_u_next) {
  return geometry == Geometry::Nonlinear
             ? fracture_impl<true>(lattice, state, ratios, previous_in_u_next)
             : fracture_impl<false>(lattice, state, ratios, previous_in_u_next);
}

}  // namespace ldem
