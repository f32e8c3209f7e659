// SPDX-License-Identifier: Apache-2.0
// The delay between two sampled histories, for wave-speed tests.
#pragma once

#include <algorithm>
#include <vector>

namespace ldem::testing {

/// The lag (in samples) that maximises sum_n a[n] b[n + lag], refined by a
/// parabola through the correlation at the best integer lag and its neighbours.
inline double delay_in_samples(const std::vector<double>& a, const std::vector<double>& b) {
  const long n = long(a.size());
  std::vector<double> c(n, 0.0);
  for (long lag = 0; lag < n; ++lag) {
    for (long i = 0; i + lag < n; ++i) c[lag] += a[i] * b[i + lag];
  }
  const long best = long(std::max_element(c.begin() + 1, c.end() - 1) - c.begin());
  const double cm = c[best - 1], c0 = c[best], cp = c[best + 1];
  return double(best) + 0.5 * (cm - cp) / (cm - 2 * c0 + cp);
}

}  // namespace ldem::testing
