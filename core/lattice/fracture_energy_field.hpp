// SPDX-License-Identifier: Apache-2.0
// The random field of specific fracture energy G_f (SPEC 2.3, Eq. 13): a
// stationary Gaussian field with a Gaussian correlation, mapped point by point
// to Weibull marginals. The construction is in docs/damage.md.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "model/model.hpp"

namespace ldem {

/// Weibull distribution P(G <= g) = 1 - exp(-(g / scale)^shape).
struct WeibullParameters {
  double shape = 0;  // gamma
  double scale = 0;  // beta, in the unit of the mean
};

/// Shape and scale with the given mean and coefficient of variation:
/// CV^2 = Gamma(1 + 2/gamma) / Gamma(1 + 1/gamma)^2 - 1 solved for gamma,
/// beta = mean / Gamma(1 + 1/gamma). Requires mean > 0 and 0 < cv <= 10.
WeibullParameters weibull_from_mean_cv(double mean, double cv);

/// The Weibull value with the same probability as a standard normal z:
/// beta (-ln(1 - Phi(z)))^(1/gamma), accurate in both tails.
double weibull_of_normal(double z, const WeibullParameters& w);

/// A zero-mean, unit-variance Gaussian field over a box with correlation
/// rho(d) = exp(-(dx/Lx)^2 - (dy/Ly)^2 - (dz/Lz)^2). It is the convolution of
/// white noise on a regular grid with a Gaussian kernel of standard deviation
/// L/2 per axis, normalised point by point to unit variance. The noise at
/// grid point (a, b, c) comes from the counter-based Philox generator keyed on
/// (seed, stream) with the point's global indices as the counter, so a value
/// depends only on its position, the seed and the stream: the same for any
/// thread count or evaluation order.
class CorrelatedGaussianField {
 public:
  /// `region`: where values will be asked for; `min_spacing`: the finest noise
  /// grid spacing allowed (m), which bounds memory for tiny correlation lengths.
  CorrelatedGaussianField(const Box& region, const Vec3& correlation_length, std::uint64_t seed,
                          std::uint64_t stream, double min_spacing);

  /// The field at p (m); p must lie in the region.
  double operator()(const Vec3& p) const;

 private:
  double noise_at(std::int64_t a, std::int64_t b, std::int64_t c) const;

  std::uint64_t seed_ = 0, stream_ = 0;
  std::array<double, 3> spacing_{}, sigma_{}, origin_{};
  std::array<int, 3> radius_{};         // taps each side, in grid points
  std::array<std::int64_t, 3> dims_{};  // noise points per axis
  std::vector<float> noise_;            // x fastest
};

}  // namespace ldem
