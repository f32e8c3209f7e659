// SPDX-License-Identifier: Apache-2.0
// The f-k map (the paper's Fig. 7): an FFT over time at every point, then one
// over the line at every frequency, as the paper describes; Eigen's FFT.
#include "analysis/fk_map.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>

namespace ldem {
namespace {

// Arc lengths closer than this (m) are the same recorded node.
constexpr double kSamePointTolerance = 1e-9;

Status invalid(const std::string& line, const std::string& reason) {
  return Status(StatusCode::kInvalidArgument, "f-k map of line " + line + ": " + reason);
}

bool non_decreasing_and_finite(std::span<const double> x) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || (i > 0 && x[i] < x[i - 1])) {
      return false;
    }
  }
  return true;
}

/// Linear interpolation of (x, y) (x strictly increasing) at `count` points
/// evenly spaced from x.front() to x.back(); y is read with `stride`.
void resample(std::span<const double> x, const double* y, std::size_t stride, std::size_t count,
              double* out, std::size_t out_stride) {
  const double step = (x.back() - x.front()) / double(count - 1);
  std::size_t j = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double xi = i + 1 == count ? x.back() : x.front() + step * double(i);
    while (j + 2 < x.size() && x[j + 1] < xi) {
      ++j;
    }
    const double w = (xi - x[j]) / (x[j + 1] - x[j]);
    out[i * out_stride] = (1 - w) * y[j * stride] + w * y[(j + 1) * stride];
  }
}

/// The smallest length >= n whose only prime factors are 2, 3 and 5, so
/// that the FFT runs in O(n log n): Eigen's kissfft handles a large prime
/// factor by a plain DFT (a run of 7143 steps, 19 x 47 x 8 samples, spent
/// more time in the f-k map than in the solver).
std::size_t fft_friendly_length(std::size_t n) {
  for (std::size_t m = n;; ++m) {
    std::size_t r = m;
    for (std::size_t p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return m;
  }
}

/// The largest bin with f > 0 for which `accept(m, r)` holds.
template <typename Accept>
FkPeak largest(const FkMap& map, Accept accept) {
  FkPeak best;
  const std::size_t nk = map.wavenumber.size();
  for (std::size_t m = 1; m < map.frequency.size(); ++m) {
    for (std::size_t r = 0; r < nk; ++r) {
      const double a = map.amplitude[m * nk + r];
      if (a > best.amplitude && accept(m, r)) {
        best = {map.frequency[m], map.wavenumber[r], a};
      }
    }
  }
  return best;
}

}  // namespace

std::vector<double> arc_lengths(std::span<const Vec3> positions, const Vec3& start,
                                const Vec3& end) {
  const double dx = end.x - start.x, dy = end.y - start.y, dz = end.z - start.z;
  const double length = std::sqrt(dx * dx + dy * dy + dz * dz);
  std::vector<double> s(positions.size(), 0.0);
  if (positions.empty() || !(length > 0)) {
    return s;
  }
  const Vec3& o = positions.front();
  for (std::size_t p = 0; p < positions.size(); ++p) {
    const Vec3& q = positions[p];
    s[p] = ((q.x - o.x) * dx + (q.y - o.y) * dy + (q.z - o.z) * dz) / length;
  }
  return s;
}

Result<FkMap> fk_map(const std::string& line, std::span<const double> time,
                     std::span<const double> arc_length, std::span<const double> uz,
                     const FkTheory& theory) {
  const std::size_t n = time.size(), points_given = arc_length.size();
  if (n < 4) {
    return invalid(line, "needs at least 4 samples, got " + std::to_string(n));
  }
  if (uz.size() != n * points_given) {
    return invalid(line, "u_z has " + std::to_string(uz.size()) + " values for " +
                             std::to_string(n) + " samples of " + std::to_string(points_given) +
                             " points");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(time[i]) || (i > 0 && !(time[i] > time[i - 1]))) {
      return invalid(line, "sample times must be finite and strictly increasing");
    }
  }
  if (!non_decreasing_and_finite(arc_length)) {
    return invalid(line, "points must be in order along the line (arc length non-decreasing)");
  }
  if (!(theory.p_wave_speed > 0) || !(theory.s_wave_speed > 0) || !(theory.rayleigh_speed > 0)) {
    return invalid(line, "wave speeds must be > 0");
  }

  // Merge points recorded at the same node: the first one stands for them.
  std::vector<std::size_t> kept;
  std::vector<double> s;
  for (std::size_t p = 0; p < points_given; ++p) {
    if (s.empty() || arc_length[p] - s.back() > kSamePointTolerance) {
      kept.push_back(p);
      s.push_back(arc_length[p]);
    }
  }
  const std::size_t points = s.size();
  if (points < 4) {
    return invalid(line, "needs at least 4 distinct points, got " + std::to_string(points));
  }

  // u_z on uniform grids: first along the line at each sample, then in time at
  // each point, on nt >= n instants over the same span (nt FFT-friendly).
  // grid[i * points + j] is time i, point j.
  const std::size_t nt = fft_friendly_length(n);
  std::vector<double> along(n * points), grid(nt * points);
  std::vector<double> row(points);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < points; ++j) {
      row[j] = uz[i * points_given + kept[j]];
    }
    resample(s, row.data(), 1, points, &along[i * points], 1);
  }
  for (std::size_t j = 0; j < points; ++j) {
    resample(time, &along[j], points, nt, &grid[j], points);
  }

  FkMap map;
  map.line = line;
  map.samples = nt;
  map.points = points;
  map.theory = theory;
  map.time_step = (time.back() - time.front()) / double(nt - 1);
  map.spacing = (s.back() - s.front()) / double(points - 1);
  map.frequency_step = 1.0 / (double(nt) * map.time_step);
  map.wavenumber_step = 1.0 / (double(points) * map.spacing);
  const std::size_t nf = nt / 2 + 1;
  for (std::size_t m = 0; m < nf; ++m) {
    map.frequency.push_back(double(m) * map.frequency_step);
  }
  // Ascending k: bin r holds the FFT's index (r - points / 2) mod points.
  const std::ptrdiff_t half = static_cast<std::ptrdiff_t>(points / 2);
  for (std::size_t r = 0; r < points; ++r) {
    map.wavenumber.push_back(double(std::ptrdiff_t(r) - half) * map.wavenumber_step);
  }

  // Over time at every point: U_j(f_m) = sum_i u(t_i, s_j) exp(-2 pi i f_m t_i).
  Eigen::FFT<double> fft;
  std::vector<std::vector<std::complex<double>>> spectra(points);
  std::vector<double> history(nt);
  for (std::size_t j = 0; j < points; ++j) {
    for (std::size_t i = 0; i < nt; ++i) {
      history[i] = grid[i * points + j];
    }
    fft.fwd(spectra[j], history);
  }
  // Over the line at every frequency with exp(+2 pi i k s), so that a wave
  // cos(2 pi (f t - k s)) travelling towards the last point has k > 0. Eigen's
  // inverse transform is that sum divided by its length.
  map.amplitude.assign(nf * points, 0.0);
  std::vector<std::complex<double>> across(points), transformed;
  const double scale = 1.0 / double(nt);  // (points * inverse) / (nt * points)
  for (std::size_t m = 0; m < nf; ++m) {
    for (std::size_t j = 0; j < points; ++j) {
      across[j] = spectra[j][m];
    }
    fft.inv(transformed, across);
    // The one-sided spectrum doubles every frequency but 0 and Nyquist.
    const double fold = (m == 0 || (nt % 2 == 0 && m == nt / 2)) ? 1.0 : 2.0;
    for (std::size_t r = 0; r < points; ++r) {
      const std::ptrdiff_t q =
          (std::ptrdiff_t(r) - half + std::ptrdiff_t(points)) % std::ptrdiff_t(points);
      map.amplitude[m * points + r] = fold * scale * std::abs(transformed[std::size_t(q)]);
    }
  }

  map.peak = largest(map, [](std::size_t, std::size_t) { return true; });
  const std::array<double, 3> speeds{theory.p_wave_speed, theory.s_wave_speed,
                                     theory.rayleigh_speed};
  for (std::size_t v = 0; v < 3; ++v) {
    map.line_peaks[v] = largest(map, [&](std::size_t m, std::size_t r) {
      return std::abs(map.wavenumber[r] - map.frequency[m] / speeds[v]) <=
             map.wavenumber_step * (1 + 1e-9);
    });
  }
  return map;
}

}  // namespace ldem
