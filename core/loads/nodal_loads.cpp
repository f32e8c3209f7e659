// SPDX-License-Identifier: Apache-2.0
#include "loads/nodal_loads.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <tuple>

namespace ldem {
namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

// Overlap length of [a0, a1] and [b0, b1].
double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

}  // namespace

NodalLoads build_nodal_loads(const Model& model, const Lattice& lattice) {
  const LatticeGrid& g = lattice.grid;
  const double l = lattice.cell_size;
  NodalLoads loads;
  // Forces keyed by DOF so that several excitations on one DOF become one entry.
  std::map<std::tuple<int, std::uint32_t, int>, std::vector<ForcedDof::Term>> forces;
  auto add_force = [&](const NodeRef& node, int axis, std::uint32_t e, double weight) {
    forces[{int(node.kind), std::uint32_t(g.slot(node)), axis}].push_back({e, weight});
  };

  for (std::uint32_t e = 0; e < model.excitations.size(); ++e) {
    const ExcitationModel& ex = model.excitations[e];
    std::visit(
        Overloaded{
            [&](const PrescribedDisplacementTarget& t) {
              const NodeRef node = lattice.nearest_node(t.point);
              loads.prescribed.push_back(
                  {{node.kind, std::uint32_t(g.slot(node)), std::uint8_t(t.axis)},
                   e,
                   t.release_time.value_or(std::numeric_limits<double>::infinity()),
                   ex.active_from});
            },
            [&](const PointForceTarget& t) {
              add_force(lattice.nearest_node(t.point), int(t.axis), e, ex.amplitude);
            },
            [&](const PressureTarget& t) {
              const int normal = face_axis(t.face);
              const int u = (normal + 1) % 3, w = (normal + 2) % 3;
              const std::array<std::uint32_t, 3> n{g.nx, g.ny, g.nz};
              // Positive pressure pushes into the body: -normal on a max face.
              const double sign = face_is_max(t.face) ? -1.0 : 1.0;
              for (std::uint32_t b = 0; b < n[w]; ++b) {
                for (std::uint32_t a = 0; a < n[u]; ++a) {
                  const double u0 = lattice.origin[u] + a * l, w0 = lattice.origin[w] + b * l;
                  const double area = overlap(u0, u0 + l, t.rectangle.min[u], t.rectangle.max[u]) *
                                      overlap(w0, w0 + l, t.rectangle.min[w], t.rectangle.max[w]);
                  std::array<std::uint32_t, 3> cell{};
                  cell[normal] = face_is_max(t.face) ? n[normal] - 1 : 0;
                  cell[u] = a;
                  cell[w] = b;
                  // Pressure acts only where there is material under the face.
                  if (area <= 0 || model.cell_material_of(cell[0], cell[1], cell[2]) == nullptr) {
                    continue;
                  }
                  for (std::uint32_t o = 0; o < 4; ++o) {
                    std::array<std::uint32_t, 3> c{};
                    c[normal] = face_is_max(t.face) ? n[normal] : 0;
                    c[u] = a + (o & 1);
                    c[w] = b + ((o >> 1) & 1);
                    add_force({NodeKind::Corner, c[0], c[1], c[2]}, normal, e,
                              sign * ex.amplitude * area / 4);
                  }
                }
              }
            },
        },
        ex.target);
  }
  for (auto& [key, terms] : forces) {
    const auto [kind, slot, axis] = key;
    ForcedDof f{{NodeKind(kind), slot, std::uint8_t(axis)}, std::move(terms), -1};
    for (std::size_t p = 0; p < loads.prescribed.size(); ++p) {
      const Dof& d = loads.prescribed[p].dof;
      if (d.kind == f.dof.kind && d.slot == f.dof.slot && d.axis == f.dof.axis) {
        f.prescribed = std::int32_t(p);
      }
    }
    loads.forced.push_back(std::move(f));
  }
  return loads;
}

}  // namespace ldem
