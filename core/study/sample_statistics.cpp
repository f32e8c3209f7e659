// SPDX-License-Identifier: Apache-2.0
// Sample statistics over realisations. The mean and the sum of squares are
// taken in two passes, which keeps the variance of nearly equal values exact
// where one pass would cancel.
#include "study/sample_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ldem {

double quantile(std::span<const double> sorted, double p) {
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const std::size_t low = static_cast<std::size_t>(std::floor(h));
  if (low + 1 >= sorted.size()) return sorted.back();
  return sorted[low] + (h - static_cast<double>(low)) * (sorted[low + 1] - sorted[low]);
}

SampleStatistics sample_statistics(std::span<const double> values) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> finite;
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  SampleStatistics s;
  s.count = finite.size();
  if (finite.empty()) {
    s.mean = s.std = s.cv = s.q05 = s.q50 = s.q95 = kNaN;
    return s;
  }
  double sum = 0;
  for (double v : finite) sum += v;
  s.mean = sum / static_cast<double>(s.count);
  if (s.count >= 2) {
    double squares = 0;
    for (double v : finite) squares += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(squares / static_cast<double>(s.count - 1));
  } else {
    s.std = kNaN;
  }
  s.cv = (std::isnan(s.std) || s.mean == 0) ? kNaN : s.std / std::abs(s.mean);
  std::sort(finite.begin(), finite.end());
  s.q05 = quantile(finite, 0.05);
  s.q50 = quantile(finite, 0.5);
  s.q95 = quantile(finite, 0.95);
  return s;
}

}  // namespace ldem
