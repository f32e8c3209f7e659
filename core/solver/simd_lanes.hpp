// SPDX-License-Identifier: Apache-2.0
// The vector type of the per-row sweeps (forces, damage): one register of
// doubles, std::experimental::simd. Float data (stiffness, strains) is
// loaded and widened, so that every double value fills one register (GCC's
// auto-vectoriser sizes such mixed loops for a register of floats: every
// double then takes two and the intermediates spill, 113 spills an iteration
// of the force sweep on AVX-512). Rows are padded to whole vectors
// (LatticeGrid::row_stride); lanes beyond a row's nodes see ghost slots.
#pragma once

#include <cstddef>
// GCC 12's AVX-512 intrinsics warn about their own _mm512_undefined_pd()
// (-Wmaybe-uninitialized, GCC bug 105593) wherever they are inlined.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <experimental/simd>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace ldem::simd {

namespace stdx = std::experimental;
using Lanes = stdx::native_simd<double>;
using FloatLanes = stdx::rebind_simd_t<float, Lanes>;
using Mask = Lanes::mask_type;
inline constexpr std::size_t kLanes = Lanes::size();
static_assert(kLanes <= 8, "LatticeGrid::row_stride pads rows for up to 8 lanes");

inline Lanes load(const double* p) { return Lanes(p, stdx::element_aligned); }
inline Lanes load(const float* p) {
  return stdx::static_simd_cast<Lanes>(FloatLanes(p, stdx::element_aligned));
}
inline void store(const Lanes& v, double* p) { v.copy_to(p, stdx::element_aligned); }
/// Rounds to float (to nearest, as static_cast<float>).
inline void store(const Lanes& v, float* p) {
  stdx::static_simd_cast<FloatLanes>(v).copy_to(p, stdx::element_aligned);
}
/// c ? a : b lane by lane.
inline Lanes select(const Mask& c, const Lanes& a, Lanes b) {
  stdx::where(c, b) = a;
  return b;
}

}  // namespace ldem::simd
