// SPDX-License-Identifier: Apache-2.0
#include "model/time_function.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ldem {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

constexpr double kPi = std::numbers::pi;

}  // namespace

double TimeFunction::operator()(double t) const {
  return std::visit(Overloaded{
                        [t](const SineBurst& f) {
                          // Eq. 18; SPEC 4: Eq. 19's divisor t_a is read as t_d = t_b - t_a.
                          if (t < f.start_time || t > f.end_time) return 0.0;
                          const double td = f.end_time - f.start_time;
                          return std::sin(2 * kPi * f.frequency * t) *
                                 std::sin(kPi * (t - f.start_time) / td);
                        },
                        [t](const ParabolicPulse& f) {
                          if (t < f.start_time || t > f.end_time) return 0.0;
                          const double d = f.end_time - f.start_time;
                          return 4 * (t - f.start_time) * (f.end_time - t) / (d * d);
                        },
                        [t](const Ricker& f) {
                          const double a = std::pow(kPi * f.peak_frequency * (t - f.delay), 2);
                          return (1 - 2 * a) * std::exp(-a);
                        },
                        [t](const Tabulated& f) {
                          if (t <= f.times.front()) return f.values.front();
                          if (t >= f.times.back()) return f.values.back();
                          const auto it = std::upper_bound(f.times.begin(), f.times.end(), t);
                          const std::size_t i = std::size_t(it - f.times.begin());
                          const double w = (t - f.times[i - 1]) / (f.times[i] - f.times[i - 1]);
                          return f.values[i - 1] + w * (f.values[i] - f.values[i - 1]);
                        },
                        [t](const Constant& f) { return t >= f.start_time ? 1.0 : 0.0; },
                    },
                    kind_);
}

std::optional<double> TimeFunction::end_time() const {
  return std::visit(Overloaded{
                        [](const SineBurst& f) -> std::optional<double> { return f.end_time; },
                        [](const ParabolicPulse& f) -> std::optional<double> { return f.end_time; },
                        [](const Ricker&) -> std::optional<double> { return std::nullopt; },
                        [](const Tabulated& f) -> std::optional<double> { return f.times.back(); },
                        [](const Constant&) -> std::optional<double> { return std::nullopt; },
                    },
                    kind_);
}

std::optional<double> TimeFunction::highest_frequency() const {
  return std::visit(
      Overloaded{
          [](const SineBurst& f) -> std::optional<double> { return f.frequency; },
          [](const ParabolicPulse&) -> std::optional<double> { return std::nullopt; },
          [](const Ricker& f) -> std::optional<double> { return 2.5 * f.peak_frequency; },
          [](const Tabulated&) -> std::optional<double> { return std::nullopt; },
          [](const Constant&) -> std::optional<double> { return std::nullopt; },
      },
      kind_);
}

}  // namespace ldem
