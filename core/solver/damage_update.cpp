// SPDX-License-Identifier: Apache-2.0
#include "solver/damage_update.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "solver/bar_elongation.hpp"
#include "solver/bar_law.hpp"
#include "solver/family_rows.hpp"

namespace ldem {
namespace {

double bar_length(const Lattice& lattice, int family) {
  const Vec3 x = lattice.bar_vector(family);
  return std::sqrt(x.x * x.x + x.y * x.y + x.z * x.z);
}

// One row of a family: new kappa and tension ratio per bar, the bars that
// broke appended to `found`; returns the energy dissipated (J). `before_row`
// is scratch for the row's old kappa.
template <bool kNL>
double update_row(const Lattice& lat, int family, long r, State& state, float* before_row,
                  std::vector<BarBreak>& found) {
  const LatticeGrid& g = lat.grid;
  const NodeState& from = family_starts_at_corner(family) ? state.corners : state.centres;
  const NodeState& to = family_ends_at_corner(family) ? state.corners : state.centres;
  const Vec3 x = lat.bar_vector(family);
  const double l0 = bar_length(lat, family);
  const FamilyRow row = family_row(g, family, r);
  const std::size_t s0 = row.start, e0 = row.end, n = row.count;
  // Restrict: the loop writes only kappa, ratio and before_row, which alias
  // nothing it reads, so it vectorises without runtime alias checks.
  // Per bar one square root and two divisions (the strain; the secant ratio
  // with the dissipation slope): those bound the loop.
  const float* __restrict k_bar = lat.stiffness[family].data() + s0;
  const float* __restrict peak = lat.peak_strain[family].data() + s0;
  const float* __restrict rupture = lat.rupture_strain[family].data() + s0;
  float* __restrict kappa = state.damage.max_strain[family].data() + s0;
  float* __restrict ratio = state.damage.tension_ratio[family].data() + s0;
  float* __restrict old_kappa = before_row;
  const double* __restrict ax = from.u[0].data() + s0;
  const double* __restrict ay = from.u[1].data() + s0;
  const double* __restrict az = from.u[2].data() + s0;
  const double* __restrict bx = to.u[0].data() + e0;
  const double* __restrict by = to.u[1].data() + e0;
  const double* __restrict bz = to.u[2].data() + e0;
  double sum = 0.0;
  int broke = 0;
#pragma omp simd reduction(+ : sum) reduction(| : broke)
  for (std::size_t i = 0; i < n; ++i) {
    const double strain =
        bar_strain<kNL>(x.x, x.y, x.z, l0, bx[i] - ax[i], by[i] - ay[i], bz[i] - az[i]);
    const double before = kappa[i];
    const float reached = static_cast<float>(std::max(before, strain));
    const double after = reached;
    const double ep = peak[i], er = rupture[i];
    kappa[i] = reached;
    const SofteningTerms t = softening_terms(after, ep, er);
    ratio[i] = static_cast<float>(t.secant_ratio);
    sum += double(k_bar[i]) *
           (dissipated_ratio(after, ep, er, t.slope) - dissipated_ratio(before, ep, er, t.slope));
    old_kappa[i] = static_cast<float>(before);
    broke |= (before < er) & (after >= er);
  }
  // The bars that broke in this step, found again only in the rare row that has one.
  for (std::size_t i = 0; broke && i < n; ++i) {
    if (old_kappa[i] < rupture[i] && kappa[i] >= rupture[i]) {
      found.push_back(
          {static_cast<std::uint8_t>(family), static_cast<std::uint32_t>(s0 + i), state.step});
    }
  }
  // D = k L0^2 dissipated_ratio(kappa), k = reference * ratio.
  return sum * lat.reference_stiffness[family] * l0 * l0;
}

}  // namespace

void initialise_damage(const Lattice& lattice, BarDamageState& damage) {
  damage = {};
  if (!lattice.has_damage()) return;
  for (int f = 0; f < kBarFamilyCount; ++f) {
    damage.max_strain[f].assign(lattice.stiffness[f].size(), 0.0f);
    damage.tension_ratio[f].assign(lattice.stiffness[f].size(), 1.0f);
  }
}

double update_damage(const Lattice& lattice, State& state, Geometry geometry) {
  if (!state.damage.enabled()) return 0.0;
  const LatticeGrid& g = lattice.grid;
  // Energy per (family, row), summed in that order afterwards; breaks per
  // (family, thread): with a static schedule each thread takes one ascending
  // block of rows, so appending in family, then thread order keeps the row
  // order. So the bits are the same for any thread count. One parallel region
  // for all families: one barrier per step.
  const int threads = omp_get_max_threads();
  std::array<std::vector<double>, kBarFamilyCount> sums;
  for (int f = 0; f < kBarFamilyCount; ++f) sums[f].assign(family_row_count(g, f), 0.0);
  std::vector<std::vector<BarBreak>> found(std::size_t(kBarFamilyCount) * threads);
  const bool nonlinear = geometry == Geometry::Nonlinear;
#pragma omp parallel
  {
    std::vector<float> before(g.row_stride);
    const int t = omp_get_thread_num();
    // Row by row of start nodes, every family that starts there (three at a
    // corner row, eleven at a centre row): the displacement rows a start row
    // reaches stay in cache across its families.
    auto families_from_row = [&](int first, int last, long r) {
      for (int f = first; f <= last; ++f) {
        std::vector<BarBreak>& mine = found[std::size_t(f) * threads + t];
        sums[f][r] = nonlinear ? update_row<true>(lattice, f, r, state, before.data(), mine)
                               : update_row<false>(lattice, f, r, state, before.data(), mine);
      }
    };
    const long corner_rows = family_row_count(g, kEdgeX),
               centre_rows = family_row_count(g, kCentreX);
#pragma omp for schedule(static) nowait
    for (long r = 0; r < corner_rows; ++r) families_from_row(kEdgeX, kEdgeZ, r);
#pragma omp for schedule(static) nowait
    for (long r = 0; r < centre_rows; ++r) families_from_row(kEdgeZ + 1, kBarFamilyCount - 1, r);
  }
  double dissipated = 0.0;
  for (const std::vector<double>& family_sums : sums) {
    for (double s : family_sums) dissipated += s;
  }
  for (const std::vector<BarBreak>& list : found) {
    state.damage.breaks.insert(state.damage.breaks.end(), list.begin(), list.end());
  }
  return dissipated;
}

double dissipated_energy(const Lattice& lattice, const BarDamageState& damage) {
  if (!damage.enabled()) return 0.0;
  double total = 0.0;
  for (int f = 0; f < kBarFamilyCount; ++f) {
    const double l0 = bar_length(lattice, f);
    double sum = 0.0;
    for (std::size_t s = 0; s < lattice.stiffness[f].size(); ++s) {
      sum += double(lattice.stiffness[f][s]) * dissipated_ratio(damage.max_strain[f][s],
                                                                lattice.peak_strain[f][s],
                                                                lattice.rupture_strain[f][s]);
    }
    total += sum * lattice.reference_stiffness[f] * l0 * l0;
  }
  return total;
}

}  // namespace ldem
