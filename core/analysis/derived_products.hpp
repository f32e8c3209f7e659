// SPDX-License-Identifier: Apache-2.0
// What a run derives from its records (SPEC 2.7), stored under /derived of the
// result file (docs/derived.md) and printed by `ldemctl info`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/arrival_summary.hpp"
#include "analysis/direction_speed.hpp"
#include "analysis/fk_map.hpp"

namespace ldem {

/// An excitation's load, amplitude * f(t), sampled evenly over the run (Fig. 4).
struct ExcitationHistory {
  std::string name;
  std::string units;          // m (prescribed displacement), N (point force), Pa (pressure)
  std::vector<double> time;   // s
  std::vector<double> value;  // units
};

struct DerivedProducts {
  std::vector<ExcitationHistory> excitations;
  std::optional<ArrivalSummary> arrivals;      // none without probes or a source
  std::optional<DirectionAnalysis> direction;  // none without an arc of probes
  std::vector<FkMap> fk_maps;                  // one per line probe that has one
  /// Why a product is missing, for people: "f-k map of line x: ...".
  std::vector<std::string> notes;
};

}  // namespace ldem
