// SPDX-License-Identifier: Apache-2.0
// Scenario validation and conversion to the Model (SPEC 2, 5; STYLE 2.3).
// Every check records a FieldViolation and carries on, so a user sees all the
// problems of a file at once. Checks on the assembled lattice come last and
// only for an otherwise valid scenario, since assembly needs a sound model.
#include "model/validate.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/scenario_file.hpp"
#include "lattice/absorbing_layer.hpp"
#include "lattice/bar_strength.hpp"
#include "lattice/fracture_energy_field.hpp"
#include "lattice/lattice.hpp"
#include "solver/memory_estimate.hpp"
#include "solver/stable_step.hpp"

namespace ldem {
namespace {

constexpr std::array<const char*, 3> kAxisNames{"x", "y", "z"};
// Steps beyond 2^53 cannot be counted exactly in a double time.
constexpr double kMaxSteps = 9007199254740992.0;
// CV_Gf above 10 means a Weibull shape below 0.23: almost every bar at zero strength.
constexpr double kMaxFractureEnergyCv = 10.0;

std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string sci(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

// Physical memory of this machine in bytes, 0 if unknown.
std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? std::uint64_t(pages) * std::uint64_t(page) : 0;
}

std::string vec(const Vec3& v) { return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")"; }

std::string box_text(const Box& b) {
  return "[" + num(b.min.x) + ", " + num(b.max.x) + "] x [" + num(b.min.y) + ", " + num(b.max.y) +
         "] x [" + num(b.min.z) + ", " + num(b.max.z) + "]";
}

std::string at(std::string_view path, int i) {
  return std::string(path) + "[" + std::to_string(i) + "]";
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

Vec3 to_vec(const v1::Vec3& v) { return {v.x(), v.y(), v.z()}; }
Box to_box(const v1::Box& b) { return {to_vec(b.min()), to_vec(b.max())}; }

bool is_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool is_identifier(std::string_view s, bool allow_dot) {
  if (s.empty()) {
    return false;
  }
  for (const char c : s) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || (allow_dot && c == '.');
    if (!ok) {
      return false;
    }
  }
  return true;
}

// The inclusive index range [first, last] of lattice points origin + L (i + offset),
// 0 <= i < count, that lie in [lo - tol, hi + tol]; empty when first > last.
std::pair<std::int64_t, std::int64_t> index_range(double lo, double hi, double origin, double l,
                                                  double offset, std::int64_t count) {
  const double tol = 1e-9;
  const double a = std::ceil((lo - origin) / l - offset - tol);
  const double b = std::floor((hi - origin) / l - offset + tol);
  const double first = std::clamp(a, 0.0, static_cast<double>(count));
  const double last = std::clamp(b, -1.0, static_cast<double>(count - 1));
  return {static_cast<std::int64_t>(first), static_cast<std::int64_t>(last)};
}

struct CellRange {
  std::array<std::pair<std::int64_t, std::int64_t>, 3> axis;
  bool empty() const {
    return std::any_of(axis.begin(), axis.end(), [](const auto& r) { return r.first > r.second; });
  }
};

// Cells whose centres lie in the box (inclusive, 1e-9 L tolerance).
CellRange cells_in(const DomainModel& d, const Box& b) {
  const std::array<std::int64_t, 3> n{d.nx, d.ny, d.nz};
  CellRange r;
  for (int a = 0; a < 3; ++a) {
    r.axis[a] = index_range(b.min[a], b.max[a], d.origin[a], d.cell_size, 0.5, n[a]);
  }
  return r;
}

// Whether the box holds any node (corner or centre), as assemble() tests them.
bool box_holds_node(const DomainModel& d, const Box& b) {
  const std::array<std::int64_t, 3> n{d.nx, d.ny, d.nz};
  for (const double offset : {0.0, 0.5}) {
    bool all_axes = true;
    for (int a = 0; a < 3; ++a) {
      const std::int64_t count = offset == 0.0 ? n[a] + 1 : n[a];
      const auto [first, last] =
          index_range(b.min[a], b.max[a], d.origin[a], d.cell_size, offset, count);
      all_axes = all_axes && first <= last;
    }
    if (all_axes) {
      return true;
    }
  }
  return false;
}

std::string format_ratio(double nu) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.2f", nu);
  if (std::abs(std::strtod(buf, nullptr) - nu) > 1e-12) {
    std::snprintf(buf, sizeof buf, "%.6g", nu);
  }
  return buf;
}

class Validator {
 public:
  explicit Validator(const v1::Scenario& scenario) : s_(scenario) {}

  Result<Model> run() {
    check_name();
    check_domain();
    if (domain_ok_) {
      // Validation assembles the lattice (about the run's own size): refuse a
      // model this machine cannot hold before allocating anything for it.
      const LatticeGrid g(model_.domain.nx, model_.domain.ny, model_.domain.nz);
      const std::uint64_t needed = estimate_state_bytes(g);
      const std::uint64_t available = physical_memory_bytes();
      if (available > 0 && needed > available) {
        return Status(StatusCode::kResourceExhausted,
                      "the model needs about " + num(double(needed) / double(1ull << 30)) +
                          " GiB (" + std::to_string(g.node_count()) +
                          " nodes), more than this machine's " +
                          num(double(available) / double(1ull << 30)) + " GiB",
                      "MODEL_TOO_LARGE");
      }
    }
    check_materials();
    check_damping();
    check_ground_and_regions();
    check_boundaries();
    check_excitations();
    check_constraints();
    check_time();
    check_outputs();
    check_absorbing_layer();
    if (!violations_.empty()) {
      return Status::invalid_argument(std::move(violations_));
    }
    model_.scenario_text = to_text(s_);
    const Lattice lattice = assemble(model_);
    const double dt_limit = check_lattice(lattice);
    if (!violations_.empty()) {
      return Status::invalid_argument(std::move(violations_));
    }
    derive_report(lattice, dt_limit);
    return std::move(model_);
  }

 private:
  void add(std::string field, std::string reason) {
    violations_.push_back({std::move(field), std::move(reason)});
  }
  void warn(std::string warning) { model_.report.warnings.push_back(std::move(warning)); }

  bool finite_value(const std::string& field, double v) {
    if (!std::isfinite(v)) {
      add(field, "must be finite, got " + num(v));
      return false;
    }
    return true;
  }
  bool positive(const std::string& field, double v) {
    if (!std::isfinite(v) || !(v > 0)) {
      add(field, "must be > 0 and finite, got " + num(v));
      return false;
    }
    return true;
  }
  bool non_negative(const std::string& field, double v) {
    if (!std::isfinite(v) || !(v >= 0)) {
      add(field, "must be >= 0 and finite, got " + num(v));
      return false;
    }
    return true;
  }
  bool finite_point(const std::string& field, const Vec3& p) {
    if (!is_finite(p)) {
      add(field, "must be finite, got " + vec(p));
      return false;
    }
    return true;
  }
  // Finite, and min <= max on every axis.
  bool ordered_box(const std::string& field, const Box& b) {
    if (!is_finite(b.min) || !is_finite(b.max)) {
      add(field, "must be finite, got min " + vec(b.min) + ", max " + vec(b.max));
      return false;
    }
    for (int a = 0; a < 3; ++a) {
      if (!(b.min[a] <= b.max[a])) {
        add(field, std::string("min must be <= max on every axis, got ") + kAxisNames[a] +
                       " from " + num(b.min[a]) + " to " + num(b.max[a]));
        return false;
      }
    }
    return true;
  }
  // Finite and inside the domain box (1e-9 L tolerance); not judged when the
  // domain itself is invalid.
  bool inside_domain(const std::string& field, const Vec3& p) {
    if (!finite_point(field, p)) {
      return false;
    }
    if (!domain_ok_) {
      return true;
    }
    const Box box = model_.domain.box();
    if (!box.contains(p, 1e-9 * model_.domain.cell_size)) {
      add(field, "must lie inside the domain " + box_text(box) + ", got " + vec(p));
      return false;
    }
    return true;
  }
  std::optional<Axis> axis(const std::string& field, v1::Axis a) {
    switch (a) {
      case v1::AXIS_X:
        return Axis::X;
      case v1::AXIS_Y:
        return Axis::Y;
      case v1::AXIS_Z:
        return Axis::Z;
      case v1::AXIS_UNSPECIFIED:
        add(field, "must be set (AXIS_X, AXIS_Y or AXIS_Z), got AXIS_UNSPECIFIED");
        return std::nullopt;
      default:
        add(field, "unknown axis value " + std::to_string(static_cast<int>(a)));
        return std::nullopt;
    }
  }
  std::optional<std::uint16_t> material_ref(const std::string& field, const std::string& name) {
    if (name.empty()) {
      add(field, "must name a material, got an empty name");
      return std::nullopt;
    }
    const auto it = material_index_.find(name);
    if (it == material_index_.end()) {
      std::string known;
      for (std::size_t i = 0; i < model_.materials.size(); ++i) {
        const std::string& known_name = model_.materials[i].name;
        const auto k = material_index_.find(known_name);
        if (k != material_index_.end() && k->second == i) {
          known += (known.empty() ? "" : ", ") + known_name;
        }
      }
      add(field,
          "names no material: " + quoted(name) +
              (known.empty() ? std::string(" (there are none)") : " (materials: " + known + ")"));
      return std::nullopt;
    }
    return it->second;
  }

  void check_name() {
    model_.name = s_.name();
    model_.description = s_.description();
    if (s_.name().empty()) {
      add("name", "must not be empty");
    } else if (!is_identifier(s_.name(), true)) {
      add("name", "must match [A-Za-z0-9_.-]+, got " + quoted(s_.name()));
    }
  }

  void check_domain() {
    const v1::Domain& d = s_.domain();
    bool ok = true;
    const std::array<std::pair<const char*, std::uint32_t>, 3> cells{
        {{"cells_x", d.cells_x()}, {"cells_y", d.cells_y()}, {"cells_z", d.cells_z()}}};
    for (const auto& [name, count] : cells) {
      if (count < 1) {
        add(std::string("domain.") + name, "must be >= 1, got " + std::to_string(count));
        ok = false;
      }
    }
    ok = positive("domain.cell_size", d.cell_size()) && ok;
    ok = finite_point("domain.origin", to_vec(d.origin())) && ok;
    DomainModel& m = model_.domain;
    m.origin = to_vec(d.origin());
    m.nx = d.cells_x();
    m.ny = d.cells_y();
    m.nz = d.cells_z();
    m.cell_size = d.cell_size();
    if (ok) {
      // In double: the products of three 32-bit counts overflow 64 bits.
      const double nx = m.nx, ny = m.ny, nz = m.nz;
      const double nodes = (nx + 1) * (ny + 1) * (nz + 1) + nx * ny * nz;
      const double row_stride = std::floor((nx + 10) / 8) * 8;
      const double slots = ((ny + 1) * (nz + 1) + ny * nz) * row_stride;
      if (nodes >= static_cast<double>(kMaxNodes) || slots >= 4294967296.0) {
        add("domain",
            num(nx) + " x " + num(ny) + " x " + num(nz) + " cells make " + num(nodes) +
                " nodes; the lattice holds fewer than 2^31 nodes (and 2^32 storage slots)");
        ok = false;
      } else if (!is_finite(m.box().max)) {
        add("domain", "the far corner " + vec(m.box().max) + " is not finite");
        ok = false;
      }
    }
    domain_ok_ = ok;
  }

  void check_materials() {
    if (s_.materials_size() == 0) {
      add("materials", "at least one material is required, got none");
    }
    if (s_.materials_size() >= kRemovedCell) {
      add("materials", "at most 65534 materials, got " + std::to_string(s_.materials_size()));
    }
    for (int i = 0; i < s_.materials_size(); ++i) {
      const v1::Material& p = s_.materials(i);
      const std::string path = at("materials", i);
      if (p.name().empty()) {
        add(path + ".name", "must not be empty");
      } else if (const auto it = material_index_.find(p.name()); it != material_index_.end()) {
        add(path + ".name",
            "duplicates materials[" + std::to_string(it->second) + "].name " + quoted(p.name()));
      } else if (i <= std::numeric_limits<std::uint16_t>::max()) {
        material_index_.emplace(p.name(), static_cast<std::uint16_t>(i));
      }
      positive(path + ".young_modulus", p.young_modulus());
      const double nu = p.poisson_ratio();
      if (!std::isfinite(nu) || !(nu > -1) || !(nu < 0.5)) {
        add(path + ".poisson_ratio", "must be in (-1, 0.5), got " + num(nu));
      } else if (!(nu > 0)) {
        // Eq. 2 and 4: the diagonal bars' stiffness is (4 delta / 3) phi E L with
        // delta = 9 nu / (4 - 8 nu), zero at nu = 0 and negative below: the
        // lattice would have no shear stiffness (a mechanism) or be unstable.
        add(path + ".poisson_ratio",
            "must be > 0 for this lattice, got " + num(nu) +
                ": its diagonal bars' stiffness (Eq. 2, delta = 9 nu/(4 - 8 nu)) would be " +
                (nu == 0 ? "zero, leaving no shear stiffness" : "negative, an unstable lattice"));
      }
      positive(path + ".density", p.density());
      non_negative(path + ".damping_ratio", p.damping_ratio());
      MaterialModel m;
      m.name = p.name();
      m.young_modulus = p.young_modulus();
      m.poisson_ratio = p.poisson_ratio();
      m.density = p.density();
      m.damping_ratio = p.damping_ratio();
      if (p.has_damage()) m.damage = check_damage(path + ".damage", p.damage(), p.young_modulus());
      model_.materials.push_back(std::move(m));
    }
  }

  DamageModel check_damage(const std::string& path, const v1::DamageParameters& p,
                           double young_modulus) {
    DamageModel d;
    d.mean_fracture_energy = p.mean_fracture_energy();
    d.fracture_energy_cv = p.fracture_energy_cv();
    d.seed = p.seed();
    const bool mean_ok = positive(path + ".mean_fracture_energy", p.mean_fracture_energy());
    if (positive(path + ".fracture_energy_cv", p.fracture_energy_cv()) &&
        p.fracture_energy_cv() > kMaxFractureEnergyCv) {
      add(path + ".fracture_energy_cv",
          "must be at most " + num(kMaxFractureEnergyCv) +
              " (beyond it the Weibull shape is below 0.23: almost every bar at zero strength), "
              "got " +
              num(p.fracture_energy_cv()));
    }
    switch (p.characteristic_case()) {
      case v1::DamageParameters::kCharacteristicLength:
        if (positive(path + ".characteristic_length", p.characteristic_length())) {
          d.characteristic_length = p.characteristic_length();
        }
        break;
      case v1::DamageParameters::kPeakStrain:
        // Eq. 12: eps_p = sqrt(mu_Gf / (E d_eq)).
        if (positive(path + ".peak_strain", p.peak_strain()) && mean_ok && young_modulus > 0) {
          d.characteristic_length =
              p.mean_fracture_energy() / (young_modulus * p.peak_strain() * p.peak_strain());
        }
        break;
      case v1::DamageParameters::CHARACTERISTIC_NOT_SET:
        add(path + ".characteristic",
            "must be set: characteristic_length (d_eq, m) or peak_strain (eps_p, Eq. 12)");
        break;
    }
    const v1::Vec3& lc = p.correlation_length();
    positive(path + ".correlation_length.x", lc.x());
    positive(path + ".correlation_length.y", lc.y());
    positive(path + ".correlation_length.z", lc.z());
    d.correlation_length = to_vec(lc);
    return d;
  }

  void check_damping() {
    const v1::Damping& d = s_.damping();
    const double f_p = d.reference_frequency();
    int damped = -1;
    for (int i = 0; i < s_.materials_size(); ++i) {
      if (s_.materials(i).damping_ratio() > 0) {
        damped = i;
        break;
      }
    }
    if (!std::isfinite(f_p) || !(f_p >= 0)) {
      add("damping.reference_frequency", "must be >= 0 and finite, got " + num(f_p));
    } else if (damped >= 0 && !(f_p > 0)) {
      add("damping.reference_frequency", "must be > 0 when a material is damped (" +
                                             at("materials", damped) + " has damping_ratio " +
                                             num(s_.materials(damped).damping_ratio()) + "), got " +
                                             num(f_p));
    }
    model_.reference_frequency = f_p;
    double factor = 1;
    switch (d.convention()) {
      case v1::DAMPING_CONVENTION_UNSPECIFIED:
      case v1::DAMPING_CONVENTION_TRUE_RATIO:
        break;
      case v1::DAMPING_CONVENTION_PAPER_EQ6:
        // SPEC 4: Eq. 6 as printed, C = 2 pi xi f_p M, is a true ratio of xi / 2.
        factor = 0.5;
        break;
      default:
        add("damping.convention",
            "unknown convention value " + std::to_string(static_cast<int>(d.convention())));
    }
    for (MaterialModel& m : model_.materials) {
      m.damping_ratio *= factor;
    }
  }

  void check_ground_and_regions() {
    const std::optional<std::uint16_t> ground =
        material_ref("ground_material", s_.ground_material());
    bool map_ok = ground.has_value() && domain_ok_;
    if (ground) {
      model_.ground_material = *ground;
    }
    std::vector<std::pair<std::uint16_t, CellRange>> assignments;
    std::vector<std::pair<int, CellRange>> ranges;  // region index, its cells
    for (int i = 0; i < s_.regions_size(); ++i) {
      const v1::MaterialRegion& r = s_.regions(i);
      const std::string path = at("regions", i);
      std::optional<std::uint16_t> m;
      if (r.removed()) {
        if (!r.material().empty()) {
          add(path + ".material",
              "must be empty when removed is true (the cells are removed), got \"" + r.material() +
                  "\"");
        } else {
          m = kRemovedCell;
        }
      } else {
        m = material_ref(path + ".material", r.material());
      }
      bool ok = m.has_value();
      if (!r.has_box()) {
        add(path + ".box", "must be set");
        ok = false;
      } else if (!ordered_box(path + ".box", to_box(r.box()))) {
        ok = false;
      } else if (domain_ok_) {
        const CellRange cells = cells_in(model_.domain, to_box(r.box()));
        if (cells.empty()) {
          add(path + ".box", "selects no cell: no cell centre lies in " +
                                 box_text(to_box(r.box())) + " (the domain is " +
                                 box_text(model_.domain.box()) + ")");
          ok = false;
        } else if (m) {
          assignments.emplace_back(*m, cells);
          ranges.emplace_back(i, cells);
        }
      }
      map_ok = map_ok && ok;
    }
    if (!map_ok) {
      return;
    }
    check_region_overlaps(ranges);
    const DomainModel& d = model_.domain;
    model_.cell_material.assign(static_cast<std::size_t>(d.nx) * d.ny * d.nz,
                                model_.ground_material);
    for (const auto& [material, cells] : assignments) {  // later regions override
      for (std::int64_t k = cells.axis[2].first; k <= cells.axis[2].second; ++k) {
        for (std::int64_t j = cells.axis[1].first; j <= cells.axis[1].second; ++j) {
          for (std::int64_t i = cells.axis[0].first; i <= cells.axis[0].second; ++i) {
            model_.cell_material[model_.cell_index(static_cast<std::uint32_t>(i),
                                                   static_cast<std::uint32_t>(j),
                                                   static_cast<std::uint32_t>(k))] = material;
          }
        }
      }
    }
    if (std::any_of(s_.regions().begin(), s_.regions().end(),
                    [](const v1::MaterialRegion& r) { return r.removed(); })) {
      check_body_connected();
    }
  }

  // Later regions override earlier ones (SPEC 2.6); a region that a later
  // one covers entirely has no effect, which is a mistake, and a partial
  // overlap deserves a word.
  void check_region_overlaps(const std::vector<std::pair<int, CellRange>>& ranges) {
    for (std::size_t a = 0; a < ranges.size(); ++a) {
      for (std::size_t b = a + 1; b < ranges.size(); ++b) {
        const CellRange& x = ranges[a].second;
        const CellRange& y = ranges[b].second;
        bool overlap = true, covered = true;
        for (int axis = 0; axis < 3; ++axis) {
          const auto [x0, x1] = x.axis[axis];
          const auto [y0, y1] = y.axis[axis];
          overlap = overlap && std::max(x0, y0) <= std::min(x1, y1);
          covered = covered && y0 <= x0 && x1 <= y1;
        }
        const std::string first = at("regions", ranges[a].first);
        const std::string later = at("regions", ranges[b].first);
        if (covered) {
          add(first + ".box", "has no effect: every cell it selects is overridden by " + later);
        } else if (overlap) {
          warn(first + " and " + later + " overlap; " + later + " wins where they do");
        }
      }
    }
  }

  // Removed cells must leave one body: cells sharing a face, an edge or a
  // corner share nodes, so the body's pieces are the 26-connected components
  // of the remaining cells. A piece cut off (e.g. the load patch isolated by
  // a trench) is almost certainly a mistake in the regions.
  void check_body_connected() {
    const DomainModel& d = model_.domain;
    const std::size_t cells = model_.cell_material.size();
    std::vector<std::int32_t> piece(cells, -1);
    std::int32_t pieces = 0;
    std::vector<std::size_t> stack;
    for (std::size_t start = 0; start < cells; ++start) {
      if (model_.cell_material[start] == kRemovedCell || piece[start] >= 0) continue;
      piece[start] = pieces;
      stack.push_back(start);
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        const std::int64_t ci = std::int64_t(c % d.nx), cj = std::int64_t((c / d.nx) % d.ny),
                           ck = std::int64_t(c / (std::size_t(d.nx) * d.ny));
        for (std::int64_t dk = -1; dk <= 1; ++dk) {
          for (std::int64_t dj = -1; dj <= 1; ++dj) {
            for (std::int64_t di = -1; di <= 1; ++di) {
              const std::int64_t i = ci + di, j = cj + dj, k = ck + dk;
              if (i < 0 || j < 0 || k < 0 || i >= d.nx || j >= d.ny || k >= d.nz) continue;
              const std::size_t n =
                  model_.cell_index(std::uint32_t(i), std::uint32_t(j), std::uint32_t(k));
              if (model_.cell_material[n] == kRemovedCell || piece[n] >= 0) continue;
              piece[n] = pieces;
              stack.push_back(n);
            }
          }
        }
      }
      ++pieces;
    }
    if (pieces == 0) {
      add("regions", "the removed regions remove every cell of the domain");
    } else if (pieces > 1) {
      add("regions", "the removed regions cut the body into " + std::to_string(pieces) +
                         " disconnected pieces (a piece with the loads would float free of the " +
                         "rest); make each removed box end inside the body");
    }
  }

  void check_boundaries() {
    const v1::Boundaries& b = s_.boundaries();
    const std::array<v1::BoundaryKind, 6> kinds{b.x_min(), b.x_max(), b.y_min(),
                                                b.y_max(), b.z_min(), b.z_max()};
    for (int f = 0; f < 6; ++f) {
      const std::string path = std::string("boundaries.") + face_name(static_cast<Face>(f));
      switch (kinds[f]) {
        case v1::BOUNDARY_KIND_FREE:
          model_.faces[f] = BoundaryKind::Free;
          break;
        case v1::BOUNDARY_KIND_FIXED:
          model_.faces[f] = BoundaryKind::Fixed;
          break;
        case v1::BOUNDARY_KIND_SYMMETRY:
          model_.faces[f] = BoundaryKind::Symmetry;
          break;
        case v1::BOUNDARY_KIND_ABSORBING:
          model_.faces[f] = BoundaryKind::Absorbing;
          break;
        case v1::BOUNDARY_KIND_UNSPECIFIED:
          add(path,
              "must be set (BOUNDARY_KIND_FREE, _FIXED, _SYMMETRY or _ABSORBING), got "
              "BOUNDARY_KIND_UNSPECIFIED");
          break;
        default:
          add(path, "unknown boundary kind value " + std::to_string(static_cast<int>(kinds[f])));
      }
    }
  }

  // After the domain, faces and excitations: the default needs f_d.
  void check_absorbing_layer() {
    bool any_absorbing = false;
    for (BoundaryKind kind : model_.faces) any_absorbing |= kind == BoundaryKind::Absorbing;
    const std::string path = "boundaries.absorbing_layer";
    double f_d = 0;  // the lowest dominant frequency of the excitations
    for (const ExcitationModel& e : model_.excitations) {
      double f = 0;
      if (const auto* sine = std::get_if<SineBurst>(&e.time_function.kind())) f = sine->frequency;
      if (const auto* ricker = std::get_if<Ricker>(&e.time_function.kind())) {
        f = ricker->peak_frequency;
      }
      if (f > 0 && (f_d == 0 || f < f_d)) f_d = f;
    }
    const MaterialModel* ground =
        model_.materials.empty() ? nullptr : &model_.materials[model_.ground_material];
    AbsorbingLayerModel layer;
    bool defaulted = false;
    if (s_.boundaries().has_absorbing_layer()) {
      const v1::AbsorbingLayer& a = s_.boundaries().absorbing_layer();
      bool ok = finite_value(path + ".thickness", a.thickness()) &&
                finite_value(path + ".peak_damping", a.peak_damping()) &&
                finite_value(path + ".exponent", a.exponent());
      if (!ok) return;
      if (a.thickness() < 0) add(path + ".thickness", "must be >= 0, got " + num(a.thickness()));
      if (a.peak_damping() < 0) {
        add(path + ".peak_damping", "must be >= 0, got " + num(a.peak_damping()));
      }
      if (a.exponent() < 0) add(path + ".exponent", "must be >= 0, got " + num(a.exponent()));
      layer.thickness = std::max(a.thickness(), 0.0);
      layer.peak_damping = a.peak_damping();
      layer.exponent = a.exponent() > 0 ? a.exponent() : 2;
      if (layer.thickness > 0 && layer.peak_damping == 0) {
        if (f_d > 0) {
          layer.peak_damping = 6 * f_d;
        } else {
          add(path + ".peak_damping",
              "must be set: no excitation has a sine burst or Ricker wavelet to derive it from");
        }
      }
    } else if (any_absorbing) {
      if (f_d > 0 && ground != nullptr && ground->p_wave_speed() > 0) {
        layer = default_absorbing_layer(*ground, f_d);
        defaulted = true;
      } else {
        warn(
            "absorbing faces without an absorbing layer: no excitation has a sine burst or "
            "Ricker wavelet to size the default layer from, so only the dashpots absorb "
            "(about 5 % of a P wave's amplitude is reflected); set boundaries.absorbing_layer");
      }
    }
    if (!any_absorbing || !(layer.thickness > 0) || !domain_ok_) {
      model_.absorbing_layer = any_absorbing ? layer : AbsorbingLayerModel{};
      return;
    }
    const Vec3 extent = model_.domain.extent();
    for (int f = 0; f < 6; ++f) {
      if (model_.faces[f] != BoundaryKind::Absorbing) continue;
      const double half = extent[face_axis(static_cast<Face>(f))] / 2;
      if (layer.thickness <= half) continue;
      if (defaulted) {
        // A domain this small next to the wavelength is a test model, not a
        // half-space: the clipped layer still absorbs more than the dashpots alone.
        layer.thickness = half;
      } else {
        add(path + ".thickness", "must not exceed half the domain along the normal of boundaries." +
                                     std::string(face_name(static_cast<Face>(f))) + ", " +
                                     num(half) + " m, got " + num(layer.thickness));
        break;
      }
    }
    model_.absorbing_layer = layer;
  }

  std::optional<TimeFunction> check_time_function(const std::string& path,
                                                  const v1::TimeFunction& tf) {
    bool ok = true;
    switch (tf.kind_case()) {
      case v1::TimeFunction::kSineBurst: {
        const v1::SineBurst& f = tf.sine_burst();
        const std::string p = path + ".sine_burst";
        ok = positive(p + ".frequency", f.frequency()) && ok;
        const bool start_ok = non_negative(p + ".start_time", f.start_time());
        if (!std::isfinite(f.end_time())) {
          ok = finite_value(p + ".end_time", f.end_time()) && ok;
        } else if (start_ok && !(f.end_time() > f.start_time())) {
          add(p + ".end_time",
              "must be > start_time (t_a = " + num(f.start_time()) + "), got " + num(f.end_time()));
          ok = false;
        }
        ok = ok && start_ok;
        if (ok) {
          return TimeFunction(SineBurst{f.frequency(), f.start_time(), f.end_time()});
        }
        return std::nullopt;
      }
      case v1::TimeFunction::kParabolicPulse: {
        const v1::ParabolicPulse& f = tf.parabolic_pulse();
        const std::string p = path + ".parabolic_pulse";
        const bool start_ok = non_negative(p + ".start_time", f.start_time());
        if (!std::isfinite(f.end_time())) {
          ok = finite_value(p + ".end_time", f.end_time()) && ok;
        } else if (start_ok && !(f.end_time() > f.start_time())) {
          add(p + ".end_time",
              "must be > start_time (t0 = " + num(f.start_time()) + "), got " + num(f.end_time()));
          ok = false;
        }
        ok = ok && start_ok;
        if (ok) {
          return TimeFunction(ParabolicPulse{f.start_time(), f.end_time()});
        }
        return std::nullopt;
      }
      case v1::TimeFunction::kRicker: {
        const v1::Ricker& f = tf.ricker();
        const std::string p = path + ".ricker";
        ok = positive(p + ".peak_frequency", f.peak_frequency()) && ok;
        ok = finite_value(p + ".delay", f.delay()) && ok;
        if (ok) {
          return TimeFunction(Ricker{f.peak_frequency(), f.delay()});
        }
        return std::nullopt;
      }
      case v1::TimeFunction::kTabulated: {
        const v1::Tabulated& f = tf.tabulated();
        const std::string p = path + ".tabulated";
        if (f.times_size() < 2) {
          add(p + ".times", "needs at least 2 points, got " + std::to_string(f.times_size()));
          ok = false;
        }
        if (f.values_size() != f.times_size()) {
          add(p + ".values", "must have as many entries as times (" +
                                 std::to_string(f.times_size()) + "), got " +
                                 std::to_string(f.values_size()));
          ok = false;
        }
        for (int i = 0; i < f.times_size(); ++i) {
          const double t = f.times(i);
          if (!std::isfinite(t)) {
            add(at(p + ".times", i), "must be finite, got " + num(t));
            ok = false;
          } else if (i > 0 && std::isfinite(f.times(i - 1)) && !(t > f.times(i - 1))) {
            add(at(p + ".times", i), "times must be strictly increasing, got " + num(t) +
                                         " after " + num(f.times(i - 1)));
            ok = false;
          }
        }
        for (int i = 0; i < f.values_size(); ++i) {
          ok = finite_value(at(p + ".values", i), f.values(i)) && ok;
        }
        if (ok) {
          return TimeFunction(Tabulated{{f.times().begin(), f.times().end()},
                                        {f.values().begin(), f.values().end()}});
        }
        return std::nullopt;
      }
      case v1::TimeFunction::kConstant: {
        if (non_negative(path + ".constant.start_time", tf.constant().start_time())) {
          return TimeFunction(Constant{tf.constant().start_time()});
        }
        return std::nullopt;
      }
      case v1::TimeFunction::KIND_NOT_SET:
        break;
    }
    add(path, "must be set: one of sine_burst, parabolic_pulse, ricker, tabulated, constant");
    return std::nullopt;
  }

  void check_pressure(const std::string& p, const v1::PressurePatch& pressure, ExcitationModel& e) {
    std::optional<Face> face;
    switch (pressure.face()) {
      case v1::FACE_X_MIN:
        face = Face::XMin;
        break;
      case v1::FACE_X_MAX:
        face = Face::XMax;
        break;
      case v1::FACE_Y_MIN:
        face = Face::YMin;
        break;
      case v1::FACE_Y_MAX:
        face = Face::YMax;
        break;
      case v1::FACE_Z_MIN:
        face = Face::ZMin;
        break;
      case v1::FACE_Z_MAX:
        face = Face::ZMax;
        break;
      case v1::FACE_UNSPECIFIED:
        add(p + ".face", "must be set (FACE_X_MIN ... FACE_Z_MAX), got FACE_UNSPECIFIED");
        break;
      default:
        add(p + ".face", "unknown face value " + std::to_string(static_cast<int>(pressure.face())));
    }
    const Box rect = to_box(pressure.rectangle());
    PressureTarget target;
    target.rectangle = rect;
    if (face) {
      target.face = *face;
    }
    e.target = target;
    if (!pressure.has_rectangle()) {
      add(p + ".rectangle", "must be set");
      return;
    }
    if (!is_finite(rect.min) || !is_finite(rect.max)) {
      add(p + ".rectangle", "must be finite, got min " + vec(rect.min) + ", max " + vec(rect.max));
      return;
    }
    if (!face) {
      return;
    }
    // The coordinate normal to the face is ignored (scenario.proto).
    const int normal = face_axis(*face);
    const std::array<int, 2> in_plane{(normal + 1) % 3, (normal + 2) % 3};
    for (const int a : in_plane) {
      if (!(rect.min[a] <= rect.max[a])) {
        add(p + ".rectangle", std::string("min must be <= max on the face's axes, got ") +
                                  kAxisNames[a] + " from " + num(rect.min[a]) + " to " +
                                  num(rect.max[a]));
        return;
      }
    }
    if (!domain_ok_) {
      return;
    }
    const Box box = model_.domain.box();
    for (const int a : in_plane) {
      const double overlap = std::min(rect.max[a], box.max[a]) - std::max(rect.min[a], box.min[a]);
      if (!(overlap > 1e-9 * model_.domain.cell_size)) {
        const int u = in_plane[0], w = in_plane[1];
        add(p + ".rectangle",
            std::string("does not overlap face ") + face_name(*face) + ": the rectangle spans " +
                kAxisNames[u] + " [" + num(rect.min[u]) + ", " + num(rect.max[u]) + "] x " +
                kAxisNames[w] + " [" + num(rect.min[w]) + ", " + num(rect.max[w]) + "], the face " +
                kAxisNames[u] + " [" + num(box.min[u]) + ", " + num(box.max[u]) + "] x " +
                kAxisNames[w] + " [" + num(box.min[w]) + ", " + num(box.max[w]) +
                "] (an overlap of positive area is needed)");
        return;
      }
    }
  }

  // The excitations of the implicit single stage, or of each stage in turn,
  // with their windows in run time (SPEC 2.5).
  void check_excitations() {
    if (s_.stages_size() == 0) {
      model_.stages.push_back({"", 0, std::numeric_limits<double>::infinity()});
      for (int i = 0; i < s_.excitations_size(); ++i) {
        check_excitation(at("excitations", i), s_.excitations(i), 0);
      }
      return;
    }
    if (s_.excitations_size() > 0) {
      add("excitations", "must be empty when stages are given (" +
                             std::to_string(s_.excitations_size()) +
                             " found): put them in the stage they belong to");
    }
    std::map<std::string, int> names;
    double start = 0;
    for (int i = 0; i < s_.stages_size(); ++i) {
      const v1::Stage& st = s_.stages(i);
      const std::string path = at("stages", i);
      if (st.name().empty()) {
        add(path + ".name", "must not be empty");
      } else if (!is_identifier(st.name(), true)) {
        add(path + ".name", "must match [A-Za-z0-9_.-]+, got " + quoted(st.name()));
      } else if (const auto [it, fresh] = names.emplace(st.name(), i); !fresh) {
        add(path + ".name",
            "duplicates " + at("stages", it->second) + ".name " + quoted(st.name()));
      }
      const bool ok = positive(path + ".duration", st.duration());
      const double duration = ok ? st.duration() : 0;
      model_.stages.push_back({st.name(), start, start + duration});
      for (int j = 0; j < st.excitations_size(); ++j) {
        check_excitation(at(path + ".excitations", j), st.excitations(j),
                         static_cast<std::uint32_t>(i));
      }
      start += duration;
    }
    stages_total_ = start;
  }

  void check_excitation(const std::string& path, const v1::Excitation& x, std::uint32_t stage) {
    const StageModel& window = model_.stages[stage];
    {
      ExcitationModel e;
      e.stage = stage;
      e.active_from = window.start_time;
      e.active_until =
          s_.stages_size() > 0 ? window.end_time : std::numeric_limits<double>::infinity();
      e.name = x.name();
      e.amplitude = x.amplitude();
      finite_value(path + ".amplitude", x.amplitude());
      const std::optional<TimeFunction> tf =
          check_time_function(path + ".time_function", x.time_function());
      if (tf) {
        e.time_function = *tf;
      }
      switch (x.target_case()) {
        case v1::Excitation::kPrescribedDisplacement: {
          const v1::PrescribedDisplacement& pd = x.prescribed_displacement();
          const std::string p = path + ".prescribed_displacement";
          PrescribedDisplacementTarget t;
          t.point = to_vec(pd.point());
          inside_domain(p + ".point", t.point);
          t.axis = axis(p + ".axis", pd.axis()).value_or(Axis::Z);
          if (pd.has_release_time()) {
            non_negative(p + ".release_time", pd.release_time());
            t.release_time = pd.release_time();
          } else if (tf) {
            t.release_time = tf->end_time();  // none for a Ricker wavelet or a constant
          }
          if (s_.stages_size() > 0) {
            // Stage times are relative; a staged node is released at its stage's end at the latest.
            const double stage_length = window.end_time - window.start_time;
            t.release_time =
                window.start_time + std::min(t.release_time.value_or(stage_length), stage_length);
          }
          e.target = t;
          break;
        }
        case v1::Excitation::kPointForce: {
          const v1::PointForce& pf = x.point_force();
          const std::string p = path + ".point_force";
          PointForceTarget t;
          t.point = to_vec(pf.point());
          inside_domain(p + ".point", t.point);
          t.axis = axis(p + ".axis", pf.axis()).value_or(Axis::Z);
          e.target = t;
          break;
        }
        case v1::Excitation::kPressure:
          check_pressure(path + ".pressure", x.pressure(), e);
          break;
        case v1::Excitation::TARGET_NOT_SET:
          add(path + ".target",
              "must be set: one of prescribed_displacement, point_force, pressure");
          break;
      }
      model_.excitations.push_back(std::move(e));
      excitation_paths_.push_back(path);
    }
  }

  void check_constraints() {
    for (int i = 0; i < s_.constraints_size(); ++i) {
      const v1::Constraint& c = s_.constraints(i);
      const std::string path = at("constraints", i);
      ConstraintModel m;
      switch (c.region_case()) {
        case v1::Constraint::kBox: {
          m.box = to_box(c.box());
          if (ordered_box(path + ".box", m.box) && domain_ok_ &&
              !box_holds_node(model_.domain, m.box)) {
            add(path + ".box", "contains no node: " + box_text(m.box) + " (the domain is " +
                                   box_text(model_.domain.box()) + ")");
          }
          break;
        }
        case v1::Constraint::kAllNodes:
          m.all_nodes = c.all_nodes();
          if (!c.all_nodes()) {
            add(path + ".all_nodes", "must be true when given (or give a box), got false");
          }
          break;
        case v1::Constraint::REGION_NOT_SET:
          add(path + ".region", "must be set: a box or all_nodes: true");
          break;
      }
      m.fixed = {c.fix_x(), c.fix_y(), c.fix_z()};
      if (!c.fix_x() && !c.fix_y() && !c.fix_z()) {
        add(path, "fixes no axis: set at least one of fix_x, fix_y, fix_z");
      }
      model_.constraints.push_back(m);
    }
  }

  void check_time() {
    const v1::TimeControl& t = s_.time();
    if (s_.stages_size() > 0) {
      const double e = t.end_time();
      if (e != 0 && !(std::abs(e - stages_total_) <= 1e-9 * stages_total_)) {
        add("time.end_time", "must be 0 or the stages' total duration " + num(stages_total_) +
                                 " s when stages are given, got " + num(e));
      }
      end_time_ok_ = stages_total_ > 0;
      model_.end_time = stages_total_;
    } else {
      end_time_ok_ = positive("time.end_time", t.end_time());
      model_.end_time = t.end_time();
      model_.stages.front().end_time = model_.end_time;
    }
    if (t.has_fixed_dt()) {
      positive("time.fixed_dt", t.fixed_dt());
      model_.fixed_dt = t.fixed_dt();
    }
    const double sf = t.safety_factor();
    if (!std::isfinite(sf) || !(sf >= 0) || !(sf <= 1)) {
      add("time.safety_factor", "must be in [0, 1] (0 means the default 0.9), got " + num(sf));
    }
    model_.safety_factor = sf > 0 ? sf : 0.9;
    switch (t.geometry()) {
      case v1::GEOMETRY_UNSPECIFIED:
      case v1::GEOMETRY_NONLINEAR:
        model_.geometry = Geometry::Nonlinear;
        break;
      case v1::GEOMETRY_LINEARISED:
        model_.geometry = Geometry::Linearised;
        break;
      default:
        add("time.geometry",
            "unknown geometry value " + std::to_string(static_cast<int>(t.geometry())));
    }
  }

  void check_output_name(const std::string& field, const std::string& name,
                         std::map<std::string, std::string>& seen) {
    if (name.empty()) {
      add(field, "must not be empty");
    } else if (!is_identifier(name, false)) {
      add(field, "must match [A-Za-z0-9_-]+, got " + quoted(name));
    } else if (const auto it = seen.find(name); it != seen.end()) {
      add(field, "duplicates " + it->second + " " + quoted(name) +
                     " (probe and line names must be unique)");
    } else {
      seen.emplace(name, field);
    }
  }

  void check_outputs() {
    const v1::Outputs& o = s_.outputs();
    OutputsModel& m = model_.outputs;
    if (non_negative("outputs.energy_interval", o.energy_interval())) {
      m.energy_interval = o.energy_interval() > 0 ? o.energy_interval() : model_.end_time / 1000;
    }
    non_negative("outputs.probe_interval", o.probe_interval());
    m.probe_interval = o.probe_interval();
    std::map<std::string, std::string> names;  // name -> field path of its first use
    for (int i = 0; i < o.probes_size(); ++i) {
      const v1::PointProbe& p = o.probes(i);
      const std::string path = at("outputs.probes", i);
      check_output_name(path + ".name", p.name(), names);
      inside_domain(path + ".point", to_vec(p.point()));
      m.probes.push_back({p.name(), to_vec(p.point())});
    }
    for (int i = 0; i < o.lines_size(); ++i) {
      const v1::LineProbe& l = o.lines(i);
      const std::string path = at("outputs.lines", i);
      check_output_name(path + ".name", l.name(), names);
      inside_domain(path + ".start", to_vec(l.start()));
      inside_domain(path + ".end", to_vec(l.end()));
      if (l.count() < 2) {
        add(path + ".count", "must be >= 2, got " + std::to_string(l.count()));
      }
      m.lines.push_back({l.name(), to_vec(l.start()), to_vec(l.end()), l.count()});
    }
    if (o.snapshot_times_size() > kMaxSnapshots) {
      add("outputs.snapshot_times", "at most " + std::to_string(kMaxSnapshots) +
                                        " snapshots, got " +
                                        std::to_string(o.snapshot_times_size()));
    }
    for (int i = 0; i < o.snapshot_times_size(); ++i) {
      const double t = o.snapshot_times(i);
      const std::string path = at("outputs.snapshot_times", i);
      if (!std::isfinite(t) || !(t >= 0)) {
        add(path, "must be >= 0 and finite, got " + num(t));
      } else if (end_time_ok_ && t > model_.end_time) {
        add(path, "must be within [0, end_time = " + num(model_.end_time) + "], got " + num(t));
      }
    }
    m.snapshot_times.assign(o.snapshot_times().begin(), o.snapshot_times().end());
    std::sort(m.snapshot_times.begin(), m.snapshot_times.end());
    const auto last = std::unique(m.snapshot_times.begin(), m.snapshot_times.end());
    if (last != m.snapshot_times.end()) {
      warn("outputs.snapshot_times: " + std::to_string(m.snapshot_times.end() - last) +
           " repeated time(s) ignored");
      m.snapshot_times.erase(last, m.snapshot_times.end());
    }
  }

  // What holds a DOF of a node at zero: a face or a constraint, by field path.
  std::string held_by(const Lattice& lattice, const NodeRef& n, int axis) const {
    if (n.kind == NodeKind::Corner) {
      const std::array<std::uint32_t, 3> c{n.i, n.j, n.k};
      const std::array<std::uint32_t, 3> count{lattice.grid.nx, lattice.grid.ny, lattice.grid.nz};
      for (int f = 0; f < 6; ++f) {
        const Face face = static_cast<Face>(f);
        const int normal = face_axis(face);
        if (c[normal] != (face_is_max(face) ? count[normal] : 0)) {
          continue;
        }
        const BoundaryKind kind = model_.boundary(face);
        if (kind == BoundaryKind::Fixed || (kind == BoundaryKind::Symmetry && axis == normal)) {
          return std::string("boundaries.") + face_name(face) +
                 (kind == BoundaryKind::Fixed ? " (fixed)" : " (symmetry)");
        }
      }
    }
    const Vec3 p = lattice.position(n);
    for (std::size_t c = 0; c < model_.constraints.size(); ++c) {
      const ConstraintModel& m = model_.constraints[c];
      if (m.fixed[axis] && (m.all_nodes || m.box.contains(p, 1e-9 * lattice.cell_size))) {
        return at("constraints", static_cast<int>(c));
      }
    }
    return "a boundary or constraint";
  }

  // Checks that need the assembled lattice; returns the stability limit (s).
  double check_lattice(const Lattice& lattice) {
    std::map<std::pair<std::size_t, int>, int> driven;  // (slot + kind, axis) -> excitation
    for (std::size_t i = 0; i < model_.excitations.size(); ++i) {
      const ExcitationModel& e = model_.excitations[i];
      const std::string& path = excitation_paths_[i];
      if (const auto* pd = std::get_if<PrescribedDisplacementTarget>(&e.target)) {
        const NodeRef n = lattice.nearest_node(pd->point);
        const int a = static_cast<int>(pd->axis);
        const std::size_t slot = lattice.grid.slot(n);
        const std::string node = std::string(n.kind == NodeKind::Corner ? "corner" : "centre") +
                                 " node at " + vec(lattice.position(n));
        if (!(lattice.nodes(n.kind).mass[slot] > 0)) {
          add(path + ".prescribed_displacement.point",
              "its nearest node (" + node + ") belongs only to removed cells: it has no mass");
        } else if (lattice.nodes(n.kind).fixed[a][slot]) {
          add(path + ".prescribed_displacement.point",
              "its nearest node (" + node + ") has its " + kAxisNames[a] +
                  " displacement held at zero by " + held_by(lattice, n, a) +
                  ", so it cannot be prescribed");
        }
        const std::pair<std::size_t, int> key{slot * 2 + static_cast<std::size_t>(n.kind), a};
        if (const auto [it, fresh] = driven.emplace(key, static_cast<int>(i)); !fresh) {
          add(path + ".prescribed_displacement.point",
              "drives the same node (" + node + ") and axis as " + excitation_paths_[it->second]);
        }
      } else if (const auto* pf = std::get_if<PointForceTarget>(&e.target)) {
        const NodeRef n = lattice.nearest_node(pf->point);
        const int a = static_cast<int>(pf->axis);
        if (!(lattice.nodes(n.kind).mass[lattice.grid.slot(n)] > 0)) {
          add(path + ".point_force.point", "its nearest node (at " + vec(lattice.position(n)) +
                                               ") belongs only to removed cells: it has no mass");
        } else if (lattice.nodes(n.kind).fixed[a][lattice.grid.slot(n)]) {
          warn(path + ": the point force acts along " + kAxisNames[a] + " on a node held by " +
               held_by(lattice, n, a) + ", so it does nothing");
        }
      } else if (const auto* pr = std::get_if<PressureTarget>(&e.target)) {
        const BoundaryKind kind = model_.boundary(pr->face);
        if (kind == BoundaryKind::Fixed || kind == BoundaryKind::Symmetry) {
          warn(path + ": pressure on face " + face_name(pr->face) + ", which is " +
               (kind == BoundaryKind::Fixed ? "fixed" : "a symmetry plane") +
               ": its nodes cannot move along the normal, so the load does nothing");
        }
      }
    }
    // Probes on removed cells record a node that never moves.
    auto warn_if_massless = [&](const std::string& path, const Vec3& p) {
      const NodeRef n = lattice.nearest_node(p);
      if (!(lattice.nodes(n.kind).mass[lattice.grid.slot(n)] > 0)) {
        warn(path + ": the nearest node (at " + vec(lattice.position(n)) +
             ") belongs only to removed cells and never moves");
      }
    };
    for (std::size_t i = 0; i < model_.outputs.probes.size(); ++i) {
      warn_if_massless(at("outputs.probes", int(i)), model_.outputs.probes[i].point);
    }
    for (std::size_t i = 0; i < model_.outputs.lines.size(); ++i) {
      const LineProbeModel& line = model_.outputs.lines[i];
      int massless = 0;
      for (std::uint32_t k = 0; k < line.count; ++k) {
        const double w = double(k) / double(line.count - 1);
        const Vec3 p{line.start.x + w * (line.end.x - line.start.x),
                     line.start.y + w * (line.end.y - line.start.y),
                     line.start.z + w * (line.end.z - line.start.z)};
        const NodeRef n = lattice.nearest_node(p);
        massless += !(lattice.nodes(n.kind).mass[lattice.grid.slot(n)] > 0);
      }
      if (massless > 0) {
        warn(at("outputs.lines", int(i)) + ": " + std::to_string(massless) +
             " of its points are nodes of removed cells only, which never move");
      }
    }
    const StabilityEstimate est = estimate_stability(lattice);
    if (!(est.dt_limit > 0) || !std::isfinite(est.dt_limit)) {
      add("constraints", "every degree of freedom is held at zero: nothing can move");
      return 0;
    }
    if (model_.fixed_dt && *model_.fixed_dt > est.dt_limit) {
      add("time.fixed_dt", sci(*model_.fixed_dt) + " s exceeds the stability limit " +
                               sci(est.dt_limit) +
                               " s of this lattice (2 / omega_max); use a smaller step or "
                               "leave fixed_dt unset for safety_factor x the limit");
    }
    const double dt = model_.fixed_dt.value_or(model_.safety_factor * est.dt_limit);
    if (model_.end_time / dt > kMaxSteps) {
      add("time.end_time", num(model_.end_time) + " s at dt = " + sci(dt) + " s needs " +
                               num(model_.end_time / dt) + " steps; at most 2^53");
    }
    return est.dt_limit;
  }

  // SPEC 4: print what Eq. 7-13 derive, and warn where eps_r <= eps_p (cells
  // too large for the material: the softening branch vanishes).
  void derive_damage_report(const std::vector<bool>& used) {
    for (std::size_t i = 0; i < model_.materials.size(); ++i) {
      const MaterialModel& m = model_.materials[i];
      if (!m.damage || !used[i]) continue;
      const DamageModel& d = *m.damage;
      const BarDamageConstants c =
          bar_damage_constants(m, d.characteristic_length, model_.domain.cell_size);
      const WeibullParameters w =
          weibull_from_mean_cv(d.mean_fracture_energy, d.fracture_energy_cv);
      ModelReport::Damage r;
      r.material = m.name;
      r.characteristic_length = d.characteristic_length;
      r.peak_strain =
          std::sqrt(d.mean_fracture_energy / (m.young_modulus * d.characteristic_length));
      r.rupture_strain_longitudinal = r.peak_strain * c.rupture_factor_longitudinal;
      r.rupture_strain_diagonal = r.peak_strain * c.rupture_factor_diagonal;
      r.area_ratio_longitudinal = c.area_ratio_longitudinal;
      r.area_ratio_diagonal = c.area_ratio_diagonal;
      r.weibull_shape = w.shape;
      r.weibull_scale = w.scale;
      const double worst = std::min(c.rupture_factor_longitudinal, c.rupture_factor_diagonal);
      if (worst <= 1) {
        warn(at("materials", int(i)) + " (" + m.name + "): eps_r <= eps_p (eps_r / eps_p = " +
             num(worst) + " = d_eq (A*/A) (2/L)): cells of " + num(model_.domain.cell_size) +
             " m are too large for d_eq = " + num(d.characteristic_length) +
             " m; its bars break at eps_p with no softening and dissipate more than G_f A*");
      }
      model_.report.damage.push_back(std::move(r));
    }
  }

  void derive_report(const Lattice& lattice, double dt_limit) {
    ModelReport& r = model_.report;
    const LatticeGrid& g = lattice.grid;
    r.cells = g.cell_count();
    r.nodes = g.node_count();
    r.bars = g.bar_count();
    bool damage = false;
    for (const MaterialModel& m : model_.materials) damage |= m.damage.has_value();
    r.memory_estimate_bytes = estimate_state_bytes(g, damage);
    r.dt_limit = dt_limit;
    r.dt = model_.fixed_dt.value_or(model_.safety_factor * dt_limit);
    r.steps = static_cast<std::uint64_t>(std::ceil(model_.end_time / r.dt - 1e-9));

    std::vector<bool> used(model_.materials.size(), false);
    for (const std::uint16_t m : model_.cell_material) {
      if (m != kRemovedCell) used[m] = true;
    }
    for (std::size_t i = 0; i < model_.materials.size(); ++i) {
      const MaterialModel& m = model_.materials[i];
      const std::string label = at("materials", static_cast<int>(i)) + " (" + m.name + ")";
      if (!used[i]) {
        warn(label + ": no cell is made of it");
      }
      const double nu = m.poisson_ratio;
      if (nu != 0.25) {
        // SPEC 4: Eq. 1-4 give the right C11 and C12 but C44 / mu = 2 nu / (1 - 2 nu).
        const double shear = 2 * nu / (1 - 2 * nu);
        const double s_error = (std::sqrt(shear) - 1) * 100;
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "its shear modulus along the axes is %.2fx the continuum's (S waves %.0f%% "
                      "too %s)",
                      shear, std::abs(s_error), s_error > 0 ? "fast" : "slow");
        warn(label + ": nu = " + format_ratio(nu) +
             ": the lattice is isotropic only for nu = 0.25; " + buf);
      }
    }

    derive_damage_report(used);
    if (model_.excitations.empty()) {
      warn("no excitations: nothing drives the model, which stays at rest");
    }
    double f_max = 0;
    for (const ExcitationModel& e : model_.excitations) {
      f_max = std::max(f_max, e.time_function.highest_frequency().value_or(0));
    }
    r.highest_frequency = f_max;
    if (f_max > 0) {
      double v_r = std::numeric_limits<double>::infinity();
      std::string slowest;
      for (std::size_t i = 0; i < model_.materials.size(); ++i) {
        if (used[i] && model_.materials[i].rayleigh_wave_speed() < v_r) {
          v_r = model_.materials[i].rayleigh_wave_speed();
          slowest = model_.materials[i].name;
        }
      }
      r.lambda_min = v_r / f_max;
      r.cells_per_wavelength = r.lambda_min / model_.domain.cell_size;
      if (r.cells_per_wavelength < kMinCellsPerWavelength) {
        warn("cells per wavelength = " + num(r.cells_per_wavelength) +
             " (lambda_min = " + num(r.lambda_min) + " m: v_R = " + num(v_r) + " m/s of " +
             slowest + " at " + num(f_max) + " Hz; cell_size = " + num(model_.domain.cell_size) +
             " m) is below 8 (Aberg's rule): the shortest waves will be dispersed; use "
             "cell_size <= " +
             num(r.lambda_min / kMinCellsPerWavelength) + " m or a lower frequency");
      }
    } else if (!model_.excitations.empty()) {
      warn(
          "highest frequency unknown: no excitation has a sine burst or a Ricker wavelet, so "
          "lambda_min and cells per wavelength are not derived");
    }
  }

  const v1::Scenario& s_;
  Model model_;
  std::vector<FieldViolation> violations_;
  bool domain_ok_ = false;
  bool end_time_ok_ = false;
  double stages_total_ = 0;                    // s: the sum of the stages' durations
  std::vector<std::string> excitation_paths_;  // field path of each model_.excitations entry
  std::map<std::string, std::uint16_t> material_index_;
};

}  // namespace

Result<Model> validate(const v1::Scenario& scenario) { return Validator(scenario).run(); }

}  // namespace ldem
