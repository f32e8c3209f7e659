// SPDX-License-Identifier: Apache-2.0
// Index arithmetic of the body-centred cubic lattice (SPEC 2.1).
//
// Corner nodes (i, j, k), 0 <= i <= nx, ... sit at origin + L (i, j, k); centre
// nodes (i, j, k), 0 <= i < nx, ... at origin + L (i + 1/2, j + 1/2, k + 1/2).
// Both are stored row by row: a row is all i for one (j, k), rows ordered by
// j then k. Each row has `row_stride` slots; node i lives in slot i + 1, and
// the slots before and after the real nodes are ghosts that always hold zero
// (zero displacement, zero stiffness), so the x sweep needs no branches. A
// missing neighbour row (beyond a y or z face) is replaced by a shared zero row.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ldem {

enum class NodeKind : std::uint8_t { Corner = 0, Centre = 1 };

/// A node by kind and lattice coordinates.
struct NodeRef {
  NodeKind kind = NodeKind::Corner;
  std::uint32_t i = 0, j = 0, k = 0;
};

struct LatticeGrid {
  std::uint32_t nx = 0, ny = 0, nz = 0;
  // Slots per row, a multiple of 8 (one cache line of doubles): the ghost,
  // the nodes, padding to a multiple of 8 nodes and one more line, so that
  // the kernel's vector sweep (up to 8 lanes) runs over whole vectors and
  // reads its +x neighbours within the row.
  std::size_t row_stride = 0;

  LatticeGrid() = default;
  LatticeGrid(std::uint32_t cx, std::uint32_t cy, std::uint32_t cz)
      : nx(cx), ny(cy), nz(cz), row_stride(((cx + 1 + 7) / 8) * 8 + 8) {}

  std::size_t corner_rows() const { return std::size_t{ny + 1} * (nz + 1); }
  std::size_t centre_rows() const { return std::size_t{ny} * nz; }
  std::size_t corner_slots() const { return corner_rows() * row_stride; }
  std::size_t centre_slots() const { return centre_rows() * row_stride; }

  std::size_t corner_row(std::uint32_t j, std::uint32_t k) const {
    return j + std::size_t{ny + 1} * k;
  }
  std::size_t centre_row(std::uint32_t j, std::uint32_t k) const { return j + std::size_t{ny} * k; }
  std::size_t corner_slot(std::uint32_t i, std::uint32_t j, std::uint32_t k) const {
    return corner_row(j, k) * row_stride + i + 1;
  }
  std::size_t centre_slot(std::uint32_t i, std::uint32_t j, std::uint32_t k) const {
    return centre_row(j, k) * row_stride + i + 1;
  }
  std::size_t slot(const NodeRef& n) const {
    return n.kind == NodeKind::Corner ? corner_slot(n.i, n.j, n.k) : centre_slot(n.i, n.j, n.k);
  }
  /// The node of `kind` that owns `slot` (the inverse of slot()).
  NodeRef node(NodeKind kind, std::size_t slot) const {
    const std::size_t row = slot / row_stride;
    const std::size_t rows_per_layer = kind == NodeKind::Corner ? std::size_t{ny} + 1 : ny;
    return {kind, static_cast<std::uint32_t>(slot % row_stride - 1),
            static_cast<std::uint32_t>(row % rows_per_layer),
            static_cast<std::uint32_t>(row / rows_per_layer)};
  }

  std::uint64_t corner_count() const { return std::uint64_t{nx + 1} * (ny + 1) * (nz + 1); }
  std::uint64_t centre_count() const { return std::uint64_t{nx} * ny * nz; }
  std::uint64_t node_count() const { return corner_count() + centre_count(); }
  std::uint64_t cell_count() const { return centre_count(); }
  std::uint64_t diagonal_bar_count() const { return 8 * cell_count(); }
  std::uint64_t edge_bar_count() const {
    return std::uint64_t{nx} * (ny + 1) * (nz + 1) + std::uint64_t{nx + 1} * ny * (nz + 1) +
           std::uint64_t{nx + 1} * (ny + 1) * nz;
  }
  std::uint64_t centre_bar_count() const {
    return std::uint64_t{nx - 1} * ny * nz + std::uint64_t{nx} * (ny - 1) * nz +
           std::uint64_t{nx} * ny * (nz - 1);
  }
  std::uint64_t bar_count() const {
    return diagonal_bar_count() + edge_bar_count() + centre_bar_count();
  }
};

}  // namespace ldem
