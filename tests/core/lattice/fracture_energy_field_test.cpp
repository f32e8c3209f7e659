// SPDX-License-Identifier: Apache-2.0
// The G_f random field (SPEC 2.3, Eq. 13): Weibull parameters against the
// Gamma-function moments, sample mean and CV against the targets, the
// correlation at lag L_c against the model's exp(-1), and reproducibility.
#include "lattice/fracture_energy_field.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "lattice/bar_strength.hpp"
#include "support/model_builder.hpp"

namespace ldem {
namespace {

TEST(Weibull, ParametersReproduceMeanAndCv) {
  // CV = 1 is the exponential distribution: shape 1, scale = mean.
  const WeibullParameters exp1 = weibull_from_mean_cv(50, 1.0);
  EXPECT_NEAR(exp1.shape, 1.0, 1e-10);
  EXPECT_NEAR(exp1.scale, 50.0, 1e-8);
  for (double cv : {0.1, 0.3, 0.8, 2.0}) {
    const WeibullParameters w = weibull_from_mean_cv(50, cv);
    const double g1 = std::tgamma(1 + 1 / w.shape), g2 = std::tgamma(1 + 2 / w.shape);
    EXPECT_NEAR(w.scale * g1, 50.0, 1e-9 * 50) << cv;
    EXPECT_NEAR(std::sqrt(g2 - g1 * g1) / g1, cv, 1e-9) << cv;
  }
}

TEST(Weibull, QuantileMapMatchesTheCdf) {
  const WeibullParameters w = weibull_from_mean_cv(50, 0.8);
  for (double z : {-6.0, -2.0, -0.5, 0.0, 0.7, 3.0, 7.0}) {
    const double g = weibull_of_normal(z, w);
    const double cdf = 1 - std::exp(-std::pow(g / w.scale, w.shape));
    const double phi = 0.5 * std::erfc(-z / std::numbers::sqrt2);
    EXPECT_NEAR(cdf, phi, 1e-12 + 1e-9 * std::min(phi, 1 - phi)) << z;
  }
}

struct Sample {
  std::vector<double> gaussian, lagged;  // at p and at p + L_c e_x
};

// The field on a grid of spacing h over [0, n h) x [0, m h) x [0, q h).
Sample sample(const CorrelatedGaussianField& field, double lag, int n, int m, int q, double h) {
  Sample s;
  for (int k = 0; k < q; ++k) {
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < n; ++i) {
        const Vec3 p{i * h, j * h, k * h};
        s.gaussian.push_back(field(p));
        s.lagged.push_back(field({p.x + lag, p.y, p.z}));
      }
    }
  }
  return s;
}

TEST(CorrelatedField, MarginalsAndCorrelationMatchTheModel) {
  const double lc = 0.5, h = 0.5;
  const int n = 120, m = 60, q = 20;  // 60 x 30 x 10 m
  const Box region{{0, 0, 0}, {n * h + 1, m * h, q * h}};
  const CorrelatedGaussianField field(region, {lc, lc, lc}, 7, 0, 0.125);
  const Sample s = sample(field, lc, n, m, q, h);
  const WeibullParameters w = weibull_from_mean_cv(50, 0.8);
  double sum = 0, sum2 = 0, c = 0, a2 = 0, b2 = 0, am = 0, bm = 0;
  for (std::size_t i = 0; i < s.gaussian.size(); ++i) {
    const double g = weibull_of_normal(s.gaussian[i], w);
    sum += g;
    sum2 += g * g;
    am += s.gaussian[i];
    bm += s.lagged[i];
  }
  const double count = double(s.gaussian.size());
  am /= count;
  bm /= count;
  for (std::size_t i = 0; i < s.gaussian.size(); ++i) {
    c += (s.gaussian[i] - am) * (s.lagged[i] - bm);
    a2 += (s.gaussian[i] - am) * (s.gaussian[i] - am);
    b2 += (s.lagged[i] - bm) * (s.lagged[i] - bm);
  }
  const double mean = sum / count;
  const double cv = std::sqrt(sum2 / count - mean * mean) / mean;
  EXPECT_NEAR(mean, 50.0, 0.02 * 50.0);
  EXPECT_NEAR(cv, 0.8, 0.02 * 0.8);
  // Sampling error of a correlation estimate: (1 - rho^2) / sqrt(N_eff), with
  // N_eff the volume over the correlation volume pi^(3/2) L^3 of exp(-d^2/L^2).
  const double rho = c / std::sqrt(a2 * b2), model = std::exp(-1.0);
  const double n_eff =
      (n * h) * (m * h) * (q * h) / (std::pow(std::numbers::pi, 1.5) * lc * lc * lc);
  const double standard_error = (1 - model * model) / std::sqrt(n_eff);
  EXPECT_NEAR(rho, model, 3 * standard_error) << "n_eff " << n_eff;
  std::printf(
      "G_f mean %.3f (target 50), CV %.4f (target 0.8), rho(L_c) %.4f (model %.4f, "
      "3 sigma %.4f)\n",
      mean, cv, rho, model, 3 * standard_error);
}

TEST(CorrelatedField, SameSeedSameBitsAnyThreadCountAndOtherSeedDiffers) {
  Model model = testing::box_model(12, 4, 6);
  model.materials[0].damage = DamageModel{50, 0.8, 6.73, {0.5, 0.5, 0.5}, 42};
  auto strengths = [&](int threads, std::uint64_t seed) {
    model.materials[0].damage->seed = seed;
    omp_set_num_threads(threads);
    Lattice lat = assemble(model);
    assign_bar_strengths(model, lat);
    return lat.peak_strain;
  };
  const auto one = strengths(1, 42), two = strengths(2, 42), again = strengths(2, 42);
  const auto other = strengths(2, 43);
  std::size_t differ = 0, bars = 0;
  for (int f = 0; f < kBarFamilyCount; ++f) {
    ASSERT_EQ(one[f].size(), two[f].size());
    for (std::size_t s = 0; s < one[f].size(); ++s) {
      ASSERT_EQ(std::memcmp(&one[f][s], &two[f][s], sizeof(float)), 0) << f << " " << s;
      ASSERT_EQ(std::memcmp(&one[f][s], &again[f][s], sizeof(float)), 0);
      if (std::isfinite(one[f][s])) {
        ++bars;
        differ += one[f][s] != other[f][s];
      }
    }
  }
  EXPECT_EQ(bars, LatticeGrid(12, 4, 6).bar_count());
  EXPECT_GT(differ, bars * 99 / 100);
}

}  // namespace
}  // namespace ldem
