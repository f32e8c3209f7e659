// SPDX-License-Identifier: Apache-2.0
#include "analysis/arrival_picking.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <unsupported/Eigen/FFT>

namespace ldem {
namespace {

// The first time |x| (or x, for a non-negative series) crosses `level`.
std::optional<double> first_crossing(std::span<const double> time, const std::vector<double>& a,
                                     double level, std::size_t from = 0) {
  for (std::size_t i = std::max<std::size_t>(from, 1); i < a.size(); ++i) {
    if (a[i] >= level) {
      if (a[i - 1] >= level) return time[i - 1];
      const double w = (level - a[i - 1]) / (a[i] - a[i - 1]);
      return time[i - 1] + w * (time[i] - time[i - 1]);
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> first_motion_time(std::span<const double> time, std::span<const double> x,
                                        double fraction) {
  std::vector<double> a(x.size());
  std::transform(x.begin(), x.end(), a.begin(), [](double v) { return std::abs(v); });
  const double peak = a.empty() ? 0.0 : *std::max_element(a.begin(), a.end());
  if (!(peak > 0)) return std::nullopt;
  std::size_t i = 0;
  while (i < a.size() && a[i] < 1e-6 * peak) ++i;
  while (i + 1 < a.size() && a[i + 1] >= a[i]) ++i;
  return first_crossing(time, a, fraction * a[i]);
}

std::vector<double> envelope(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 2) {  // too short to transform: |x| is its own envelope
    std::vector<double> out(n);
    std::transform(x.begin(), x.end(), out.begin(), [](double v) { return std::abs(v); });
    return out;
  }
  std::size_t m = 1;
  while (m < 2 * n) m *= 2;  // zero padding keeps the circular wrap away
  std::vector<double> padded(m, 0.0);
  std::copy(x.begin(), x.end(), padded.begin());
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, padded);
  // Analytic signal: keep DC and Nyquist, double positive, drop negative frequencies.
  for (std::size_t k = 1; k < m / 2; ++k) spectrum[k] *= 2.0;
  for (std::size_t k = m / 2 + 1; k < m; ++k) spectrum[k] = 0.0;
  std::vector<std::complex<double>> analytic;
  fft.inv(analytic, spectrum);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = std::abs(analytic[i]);
  return out;
}

std::optional<double> group_arrival_time(std::span<const double> time, std::span<const double> x,
                                         double fraction) {
  const std::vector<double> e = envelope(x);
  const double peak = e.empty() ? 0.0 : *std::max_element(e.begin(), e.end());
  if (!(peak > 0)) return std::nullopt;
  return first_crossing(time, e, fraction * peak);
}

std::optional<double> source_pick_time(const TimeFunction& source, double duration, PickRule rule,
                                       double fraction) {
  constexpr std::size_t kSamples = 1 << 16;
  std::vector<double> t(kSamples), g(kSamples);
  for (std::size_t i = 0; i < kSamples; ++i) {
    t[i] = duration * double(i) / double(kSamples - 1);
    g[i] = source(t[i]);
  }
  return rule == PickRule::FirstMotion ? first_motion_time(t, g, fraction)
                                       : group_arrival_time(t, g, fraction);
}

}  // namespace ldem
