// SPDX-License-Identifier: Apache-2.0
// The frequency-wavenumber map of a line probe (SPEC 2.7, the paper's Fig. 7):
// the 2-D FFT of u_z(t, s) along the line, k = 1/lambda, with the maxima on
// the theoretical P, S and Rayleigh lines k = f / v (Eq. 14-16). The method is
// described in docs/derived.md.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "model/model.hpp"

namespace ldem {

/// One bin of the map.
struct FkPeak {
  double frequency = 0;   // Hz
  double wavenumber = 0;  // 1/m
  double amplitude = 0;   // m
};

/// Wave speeds whose lines k = f / v the map is searched along.
struct FkTheory {
  double p_wave_speed = 0;    // m/s, Eq. 14
  double s_wave_speed = 0;    // m/s, Eq. 15
  double rayleigh_speed = 0;  // m/s, Eq. 16 (exact root)
};

/// |U(f, k)| of u_z(t, s) on uniform grids of the line's time and arc length.
/// amplitude[m * wavenumber.size() + r] is frequency m, wavenumber r. Positive
/// k is a wave travelling from the line's first point towards its last. The
/// amplitude is scaled so that a plane wave A cos(2 pi (f t - k s)) that fills
/// the window reads A at its bin.
struct FkMap {
  std::string line;
  std::vector<double> frequency;   // Hz, (nf): 0 .. the Nyquist frequency, step frequency_step
  std::vector<double> wavenumber;  // 1/m, (nk): ascending, step wavenumber_step, 0 included
  std::vector<double> amplitude;   // m, (nf * nk)
  double frequency_step = 0;       // Hz: 1 / (n dt)
  double wavenumber_step = 0;      // 1/m: 1 / (P ds)
  double time_step = 0;            // s: dt of the uniform time grid
  double spacing = 0;              // m: ds of the uniform grid along the line
  std::size_t samples = 0;         // n: the recorded samples, rounded up to 2^a 3^b 5^c
  std::size_t points = 0;          // P, after merging points recorded at the same node
  FkTheory theory;
  FkPeak peak;  // the largest bin with f > 0
  /// The largest bin with f > 0 within one wavenumber bin of k = f / v, for
  /// v = v_P, v_S, v_R (index 0, 1, 2).
  std::array<FkPeak, 3> line_peaks{};
};

/// The f-k map of the vertical displacement of one line.
///
/// `time` (n samples, increasing), `arc_length` (P points: the distance of each
/// point from the first along the line, m) and `uz` (n * P values,
/// uz[s * P + p] at sample s, point p). Points at the same arc length (two
/// requested points that found the same node) are merged, then u_z is
/// resampled linearly onto uniform grids in t and s (the line's recorded
/// nodes need not be evenly spaced) before the FFT (Eigen's FFT module).
///
/// kInvalidArgument, naming the line and the reason, when there are fewer than
/// 4 samples or 4 distinct points, `uz` has the wrong size, times or arc
/// lengths are not non-decreasing or not finite, or a speed is not > 0. Pure.
Result<FkMap> fk_map(const std::string& line, std::span<const double> time,
                     std::span<const double> arc_length, std::span<const double> uz,
                     const FkTheory& theory);

/// The distance of each position from the first, projected on the line's
/// direction (from `start` to `end`), m. A line of zero length gives zeros.
std::vector<double> arc_lengths(std::span<const Vec3> positions, const Vec3& start,
                                const Vec3& end);

}  // namespace ldem
