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
#include "solver/simd_lanes.hpp"

namespace ldem {
namespace {

double bar_length(const Lattice& lattice, int family) {
  const Vec3 x = lattice.bar_vector(family);
  return std::sqrt(x.x * x.x + x.y * x.y + x.z * x.z);
}

using simd::Lanes;
using simd::load;
using simd::Mask;
using simd::select;
using simd::store;

// The numerator of the bar strain of lanes i.. (bar_elongation.hpp): e / L0 =
// numerator / (denominator L0). Nonlinear: l^2 - L0^2 = du.(X + d), d = X + du;
// linear: X.du.
template <bool kNL>
[[gnu::always_inline]] inline Lanes strain_numerator(const Vec3& x, const Lanes& dux,
                                                     const Lanes& duy, const Lanes& duz) {
  if constexpr (kNL) {
    return dux * (x.x + (x.x + dux)) + duy * (x.y + (x.y + duy)) + duz * (x.z + (x.z + duz));
  } else {
    return x.x * dux + x.y * duy + x.z * duz;
  }
}

// Most bars, most steps, stay below the largest strain they reached: for them
// nothing changes. That is told without a division or square root: e / L0 >
// kappa iff l^2 - L0^2 > L0^2 kappa (2 + kappa), as l > L0 (1 + kappa)
// (linearised: X.du > L0^2 kappa). The test keeps a relative margin of 1e-9:
// the computed l^2 - L0^2 and l differ from exact by ~1e-16 L0^2, which moves
// the boundary by ~1e-16 of the threshold, so no bar whose computed strain
// exceeds kappa is skipped (at kappa = 0 the test is exact: strain > 0 iff
// l^2 - L0^2 > 0). A vector of bars with none that may exceed it is left as
// it is; the others take the exact update, so the state is the same bits as
// without the test.
template <bool kNL>
double update_row(const Lattice& lat, int family, long r, State& state,
                  std::vector<BarBreak>& found) {
  const LatticeGrid& g = lat.grid;
  const NodeState& from = family_starts_at_corner(family) ? state.corners : state.centres;
  const NodeState& to = family_ends_at_corner(family) ? state.corners : state.centres;
  const Vec3 x = lat.bar_vector(family);
  const double l0 = bar_length(lat, family), l0_sq = l0 * l0;
  const FamilyRow row = family_row(g, family, r);
  const std::size_t s0 = row.start, e0 = row.end, n = row.count;
  const float* k_bar = lat.stiffness[family].data() + s0;
  const float* peak = lat.peak_strain[family].data() + s0;
  const float* rupture = lat.rupture_strain[family].data() + s0;
  float* kappa = state.damage.max_strain[family].data() + s0;
  float* ratio = state.damage.tension_ratio[family].data() + s0;
  const double* ax = from.u[0].data() + s0;
  const double* ay = from.u[1].data() + s0;
  const double* az = from.u[2].data() + s0;
  const double* bx = to.u[0].data() + e0;
  const double* by = to.u[1].data() + e0;
  const double* bz = to.u[2].data() + e0;
  const Lanes lane([](auto j) { return double(j); });
  Lanes sum(0.0);
  for (std::size_t i = 0; i < n; i += simd::kLanes) {
    // The lanes of the row's bars: those beyond (ghost slots) stay as they are.
    const Mask valid = lane < double(n - i);
    const Lanes before = load(kappa + i);
    const Lanes dux = load(bx + i) - load(ax + i), duy = load(by + i) - load(ay + i),
                duz = load(bz + i) - load(az + i);
    const Lanes numerator = strain_numerator<kNL>(x, dux, duy, duz);
    const Lanes reach = kNL ? before * (2.0 + before) : before;
    const Mask may_grow = valid & (numerator > l0_sq * reach * (1.0 - 1e-9));
    if (simd::stdx::none_of(may_grow)) continue;
    Lanes strain = numerator / (l0 * l0);
    if constexpr (kNL) {
      const Lanes dx = x.x + dux, dy = x.y + duy, dz = x.z + duz;
      strain = numerator / ((simd::stdx::sqrt(dx * dx + dy * dy + dz * dz) + l0) * l0);
    }
    // kappa in float, the precision it is stored in.
    Lanes after = select(before < strain, strain, before);
    after =
        simd::stdx::static_simd_cast<Lanes>(simd::stdx::static_simd_cast<simd::FloatLanes>(after));
    const Lanes ep = load(peak + i);
    // Still elastic (kappa <= eps_p, ratio 1, nothing dissipated): only kappa moves.
    if (simd::stdx::none_of(valid & (after > ep))) {
      store(select(valid, after, before), kappa + i);
      continue;
    }
    const Lanes k = load(k_bar + i), er = load(rupture + i);
    // softening_terms() and dissipated_ratio() of bar_law.hpp, lane by lane.
    const Lanes inverse = 1.0 / (after * (er - ep));
    const Mask elastic = after <= ep, broken = after >= er;
    const Lanes secant =
        select(elastic, Lanes(1.0), select(broken, Lanes(0.0), ep * (er - after) * inverse));
    const Lanes slope = 0.5 * ep * er * after * inverse;
    auto dissipated = [&](const Lanes& kappa_value) {
      const Mask el = kappa_value <= ep, br = kappa_value >= er;
      return select(br, 0.5 * ep * er, select(el, Lanes(0.0), slope * (kappa_value - ep)));
    };
    sum += k * (dissipated(after) - dissipated(before));  // zero in ghost lanes (k = 0)
    store(select(valid, after, before), kappa + i);
    store(select(valid, secant, load(ratio + i)), ratio + i);
    const Mask broke = valid & (before < er) & broken;
    if (simd::stdx::any_of(broke)) {
      for (std::size_t lane = 0; lane < simd::kLanes; ++lane) {
        if (broke[lane]) {
          found.push_back({static_cast<std::uint8_t>(family),
                           static_cast<std::uint32_t>(s0 + i + lane), state.step});
        }
      }
    }
  }
  // D = k L0^2 dissipated_ratio(kappa), k = reference * ratio.
  return simd::stdx::reduce(sum) * lat.reference_stiffness[family] * l0 * l0;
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
    const int t = omp_get_thread_num();
    // Row by row of start nodes, every family that starts there (three at a
    // corner row, eleven at a centre row): the displacement rows a start row
    // reaches stay in cache across its families.
    auto families_from_row = [&](int first, int last, long r) {
      for (int f = first; f <= last; ++f) {
        std::vector<BarBreak>& mine = found[std::size_t(f) * threads + t];
        sums[f][r] = nonlinear ? update_row<true>(lattice, f, r, state, mine)
                               : update_row<false>(lattice, f, r, state, mine);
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
