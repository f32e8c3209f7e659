// SPDX-License-Identifier: Apache-2.0
// Scenario validation and conversion to the Model (SPEC 2, 5; STYLE 2.3): the
// section converters in order, each adding its violations to one sink, then
// the report of a model that passed them all. Nothing here builds the
// lattice: that is solver/prepare.
#include "model/validate.hpp"

#include <unistd.h>

#include <string>
#include <utility>

#include "io/scenario_file.hpp"
#include "lattice/lattice_grid.hpp"
#include "lattice/memory_estimate.hpp"
#include "model/conversion.hpp"

namespace ldem {
namespace {

// Physical memory of this machine in bytes, 0 if unknown.
std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
}

}  // namespace

Result<Model> validate(const v1::Scenario& scenario) {
  Conversion c(scenario);
  convert_name(c);
  convert_domain(c);
  if (c.domain_ok) {
    // A run of the model needs about this much: refuse a model this machine
    // cannot hold before anything is allocated for it.
    const LatticeGrid g(c.model.domain.nx, c.model.domain.ny, c.model.domain.nz);
    const std::uint64_t needed = estimate_state_bytes(g);
    const std::uint64_t available = physical_memory_bytes();
    if (available > 0 && needed > available) {
      return Status(StatusCode::kResourceExhausted,
                    "the model needs about " + num(double(needed) / double(1ull << 30)) + " GiB (" +
                        std::to_string(g.node_count()) + " nodes), more than this machine's " +
                        num(double(available) / double(1ull << 30)) + " GiB",
                    "MODEL_TOO_LARGE");
    }
  }
  convert_materials(c);
  convert_damping(c);
  convert_regions(c);
  convert_boundaries(c);
  convert_excitations(c);
  convert_constraints(c);
  convert_time(c);
  convert_outputs(c);
  convert_absorbing_layer(c);
  if (!c.violations.empty()) {
    return Status::invalid_argument(std::move(c.violations));
  }
  c.model.scenario_text = to_text(scenario);
  warn_idle_pressures(c);
  derive_report(c);
  warn_implausible(c);
  return std::move(c.model);
}

}  // namespace ldem
