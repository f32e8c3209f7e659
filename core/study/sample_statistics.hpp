// SPDX-License-Identifier: Apache-2.0
// Statistics of a summary across realisations: mean, standard deviation,
// coefficient of variation and quantiles, each with its definition stated
// (docs/studies.md).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace ldem {

struct SampleStatistics {
  std::size_t count = 0;  // finite values used; NaNs (undefined summaries) are left out
  double mean = 0;        // arithmetic mean
  double std = 0;         // sample standard deviation, divisor count - 1; NaN for count < 2
  double cv = 0;          // std / |mean|; NaN when std is NaN or mean is 0
  double q05 = 0, q50 = 0, q95 = 0;  // quantile() at 0.05, 0.5, 0.95
};

/// The p-quantile (0 <= p <= 1) of `sorted` (ascending, finite, non-empty)
/// by linear interpolation between order statistics (Hyndman and Fan's type
/// 7, the default of R and NumPy): h = (n - 1) p, q = x[floor h] + (h -
/// floor h) (x[floor h + 1] - x[floor h]).
double quantile(std::span<const double> sorted, double p);

/// The statistics of the finite values of `values`; every field but count is
/// NaN when there are none.
SampleStatistics sample_statistics(std::span<const double> values);

}  // namespace ldem
