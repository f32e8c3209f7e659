// SPDX-License-Identifier: Apache-2.0
#include "lattice/fracture_energy_field.hpp"

#include <Random123/philox.h>
#include <Random123/boxmuller.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ldem {

WeibullParameters weibull_from_mean_cv(double mean, double cv) {
  // ln(CV^2 + 1) = lgamma(1 + 2/g) - 2 lgamma(1 + 1/g) falls monotonically in g.
  const double target = std::log1p(cv * cv);
  auto log_ratio = [](double g) { return std::lgamma(1 + 2 / g) - 2 * std::lgamma(1 + 1 / g); };
  double lo = 0.05, hi = 1000;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    (log_ratio(mid) > target ? lo : hi) = mid;
  }
  WeibullParameters w;
  w.shape = 0.5 * (lo + hi);
  w.scale = mean / std::exp(std::lgamma(1 + 1 / w.shape));
  return w;
}

double weibull_of_normal(double z, const WeibullParameters& w) {
  // -ln(1 - Phi(z)): via log1p(-Phi) where Phi is small, else via the upper tail.
  const double e = z < 0 ? -std::log1p(-0.5 * std::erfc(-z / std::numbers::sqrt2))
                         : -std::log(0.5 * std::erfc(z / std::numbers::sqrt2));
  return w.scale * std::pow(e, 1 / w.shape);
}

CorrelatedGaussianField::CorrelatedGaussianField(const Box& region, const Vec3& correlation_length,
                                                 std::uint64_t seed, std::uint64_t stream,
                                                 double min_spacing)
    : seed_(seed), stream_(stream) {
  for (int a = 0; a < 3; ++a) {
    // Correlation exp(-d^2/L^2) is the self-convolution of exp(-x^2/(2 s^2)) with s = L/2.
    sigma_[a] = 0.5 * correlation_length[a];
    // A grid spacing at most s makes the discrete sums match the continuous
    // convolution to ~exp(-2 pi^2) (Poisson summation).
    spacing_[a] = std::max(sigma_[a], min_spacing);
    radius_[a] = static_cast<int>(std::ceil(4 * sigma_[a] / spacing_[a]));
    // Global grid indices count from 0 at the region's minimum corner.
    origin_[a] = region.min[a];
    const double extent = region.max[a] - region.min[a];
    dims_[a] = static_cast<std::int64_t>(std::ceil(extent / spacing_[a])) + 1 + 2 * radius_[a];
  }
  noise_.resize(static_cast<std::size_t>(dims_[0] * dims_[1] * dims_[2]));
#pragma omp parallel for schedule(static)
  for (std::int64_t c = 0; c < dims_[2]; ++c) {
    for (std::int64_t b = 0; b < dims_[1]; ++b) {
      for (std::int64_t a = 0; a < dims_[0]; ++a) {
        noise_[static_cast<std::size_t>(a + dims_[0] * (b + dims_[1] * c))] =
            static_cast<float>(noise_at(a - radius_[0], b - radius_[1], c - radius_[2]));
      }
    }
  }
}

double CorrelatedGaussianField::noise_at(std::int64_t a, std::int64_t b, std::int64_t c) const {
  const r123::Philox4x32 philox;
  const r123::Philox4x32::key_type key = {
      {static_cast<std::uint32_t>(seed_), static_cast<std::uint32_t>(seed_ >> 32)}};
  // The stream (the material) and the three indices, each as 32 bits of the counter.
  const r123::Philox4x32::ctr_type counter = {
      {static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(c),
       static_cast<std::uint32_t>(stream_)}};
  const r123::Philox4x32::ctr_type r = philox(counter, key);
  const std::uint64_t u0 = (std::uint64_t{r[0]} << 32) | r[1];
  const std::uint64_t u1 = (std::uint64_t{r[2]} << 32) | r[3];
  return r123::boxmuller(u0, u1).x;
}

double CorrelatedGaussianField::operator()(const Vec3& p) const {
  constexpr int kMaxTaps = 9;  // 2 * 4 + 1: the spacing is at least sigma
  std::array<std::array<double, kMaxTaps>, 3> w{};
  std::array<std::int64_t, 3> first{};
  std::array<int, 3> taps{};
  double norm = 1;
  for (int a = 0; a < 3; ++a) {
    const double x = (p[a] - origin_[a]) / spacing_[a];  // in grid units, >= 0
    const auto nearest = static_cast<std::int64_t>(
        std::lround(std::clamp(x, 0.0, double(dims_[a] - 1 - 2 * radius_[a]))));
    first[a] = nearest - radius_[a];
    taps[a] = std::min(2 * radius_[a] + 1, kMaxTaps);
    double sum2 = 0;
    for (int t = 0; t < taps[a]; ++t) {
      const double d = (double(first[a] + t) - x) * spacing_[a] / sigma_[a];
      w[a][t] = std::exp(-0.5 * d * d);
      sum2 += w[a][t] * w[a][t];
    }
    norm *= sum2;
    first[a] += radius_[a];  // into the padded array
  }
  double sum = 0;
  for (int c = 0; c < taps[2]; ++c) {
    for (int b = 0; b < taps[1]; ++b) {
      const float* row =
          noise_.data() + (first[0] + dims_[0] * (first[1] + b + dims_[1] * (first[2] + c)));
      double s = 0;
      for (int a = 0; a < taps[0]; ++a) s += w[0][a] * double(row[a]);
      sum += w[1][b] * w[2][c] * s;
    }
  }
  return sum / std::sqrt(norm);
}

}  // namespace ldem
