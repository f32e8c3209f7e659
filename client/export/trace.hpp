// SPDX-License-Identifier: Apache-2.0
// One component of one recorded quantity at one receiver, evenly sampled:
// what `ldemctl export` writes as CSV, SAC or miniSEED.
#pragma once

#include <string>
#include <vector>

#include "model/model.hpp"

namespace ldem::cli {

struct Trace {
  std::string station;        // the probe's name, or <line>_<point> for a line's point
  int axis = 2;               // 0, 1, 2: x, y, z
  std::string quantity;       // displacement, velocity or acceleration
  std::string units;          // m, m/s or m/s^2
  std::vector<double> times;  // s: when each sample was taken
  double begin = 0;           // s: times.front()
  double delta = 0;           // s: the sample interval; 0 when uneven
  std::vector<double> samples;
  Vec3 position;  // m: where the recorded node is
};

}  // namespace ldem::cli
