// SPDX-License-Identifier: Apache-2.0
// Every real node of a lattice (no ghosts), for tests that set a field node
// by node or sum over nodes.
#pragma once

#include "lattice/lattice.hpp"

namespace ldem::testing {

/// Calls f(node, slot, position) for every corner, then every centre node.
template <typename F>
void for_each_node(const Lattice& lat, F&& f) {
  const LatticeGrid& g = lat.grid;
  for (NodeKind kind : {NodeKind::Corner, NodeKind::Centre}) {
    const std::uint32_t extra = kind == NodeKind::Corner ? 1 : 0;
    for (std::uint32_t k = 0; k < g.nz + extra; ++k) {
      for (std::uint32_t j = 0; j < g.ny + extra; ++j) {
        for (std::uint32_t i = 0; i < g.nx + extra; ++i) {
          const NodeRef n{kind, i, j, k};
          f(n, g.slot(n), lat.position(n));
        }
      }
    }
  }
}

}  // namespace ldem::testing
