// SPDX-License-Identifier: Apache-2.0
// Dimensionless time functions of the excitations (SPEC 2.5; Eq. 18-19).
#pragma once

#include <optional>
#include <variant>
#include <vector>

namespace ldem {

/// Eq. 18: sin(2 pi f t) sin(pi (t - t_a) / (t_b - t_a)) on [t_a, t_b].
struct SineBurst {
  double frequency = 0, start_time = 0, end_time = 0;
};
/// 4 (t - t0)(t1 - t) / (t1 - t0)^2 on [t0, t1].
struct ParabolicPulse {
  double start_time = 0, end_time = 0;
};
/// (1 - 2a) exp(-a), a = (pi f (t - t0))^2.
struct Ricker {
  double peak_frequency = 0, delay = 0;
};
/// Piecewise linear; end values hold outside the table.
struct Tabulated {
  std::vector<double> times, values;
};
/// A unit step at start_time.
struct Constant {
  double start_time = 0;
};

class TimeFunction {
 public:
  using Kind = std::variant<SineBurst, ParabolicPulse, Ricker, Tabulated, Constant>;
  TimeFunction() = default;
  explicit TimeFunction(Kind kind) : kind_(std::move(kind)) {}

  /// The function's value at time t (s).
  double operator()(double t) const;
  /// The time after which the function no longer changes, if it has one.
  std::optional<double> end_time() const;
  /// The highest frequency (Hz) of significant content, for lambda_min: f of a
  /// sine burst, 2.5 f of a Ricker wavelet (its spectrum is down to 1 % there),
  /// none for the others.
  std::optional<double> highest_frequency() const;
  const Kind& kind() const { return kind_; }

 private:
  Kind kind_ = Constant{};
};

}  // namespace ldem
