// SPDX-License-Identifier: Apache-2.0
// Arrival times picked from probe histories (SPEC 2.7). The rules, and why
// they are what they are, are in docs/arrival-picking.md.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "model/time_function.hpp"

namespace ldem {

/// First motion: with the reference amplitude the first local maximum of |x|
/// (the first peak of the first wave group, once |x| exceeds 1e-6 of its
/// largest value), the first time |x| reaches `fraction` of the reference,
/// interpolated linearly between samples. None if x is identically zero.
std::optional<double> first_motion_time(std::span<const double> time, std::span<const double> x,
                                        double fraction);

/// Group arrival: the first time the envelope of x (the modulus of its
/// analytic signal) reaches `fraction` of the envelope's maximum.
std::optional<double> group_arrival_time(std::span<const double> time, std::span<const double> x,
                                         double fraction);

/// The envelope of x: |x + i H[x]|, H the Hilbert transform (by FFT, zero padded).
std::vector<double> envelope(std::span<const double> x);

/// What the same rule picks on the source's time function itself, sampled
/// finely over [0, duration]: subtracting it from a receiver's pick gives the
/// travel time, free of the rule's own lag behind the true onset.
enum class PickRule { FirstMotion, GroupArrival };
std::optional<double> source_pick_time(const TimeFunction& source, double duration, PickRule rule,
                                       double fraction);

}  // namespace ldem
