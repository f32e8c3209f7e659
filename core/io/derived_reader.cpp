// SPDX-License-Identifier: Apache-2.0
#include "io/derived_reader.hpp"

#include <cmath>

#include "io/hdf5_access.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;
using hdf5::Handle;

/// Reads values into a struct field by field; the first failure sticks, naming
/// the group it happened in.
class GroupReader {
 public:
  GroupReader(hid_t group, std::string path) : group_(group), path_(std::move(path)) {}

  std::vector<double> doubles(const std::string& name, std::size_t expected) {
    if (!status_.ok()) {
      return {};
    }
    Result<std::vector<double>> v = hdf5::read_doubles(group_, name);
    if (!v.ok()) {
      fail(v.status());
      return {};
    }
    if (v->size() != expected) {
      fail(Status(StatusCode::kDataLoss, name + " has " + std::to_string(v->size()) +
                                             " values, expected " + std::to_string(expected)));
      return {};
    }
    return std::move(v).value();
  }
  std::vector<double> doubles(const std::string& name) {
    if (!status_.ok()) {
      return {};
    }
    Result<std::vector<double>> v = hdf5::read_doubles(group_, name);
    return v.ok() ? std::move(v).value() : (fail(v.status()), std::vector<double>{});
  }
  std::vector<std::string> strings(const std::string& name) {
    if (!status_.ok()) {
      return {};
    }
    Result<std::vector<std::string>> v = hdf5::read_strings(group_, name);
    return v.ok() ? std::move(v).value() : (fail(v.status()), std::vector<std::string>{});
  }
  double number(const char* name) {
    if (!status_.ok()) {
      return 0;
    }
    Result<double> v = hdf5::read_number_attribute(group_, name);
    return v.ok() ? v.value() : (fail(v.status()), 0.0);
  }
  std::vector<double> numbers(const char* name, std::size_t expected) {
    if (!status_.ok()) {
      return std::vector<double>(expected, 0.0);
    }
    Result<std::vector<double>> v = hdf5::read_numbers_attribute(group_, name);
    if (v.ok() && v->size() == expected) {
      return std::move(v).value();
    }
    fail(v.ok() ? Status(StatusCode::kDataLoss, std::string("attribute ") + name + " has " +
                                                    std::to_string(v->size()) +
                                                    " values, expected " + std::to_string(expected))
                : v.status());
    return std::vector<double>(expected, 0.0);
  }
  std::string text(const char* name) {
    if (!status_.ok()) {
      return {};
    }
    Result<std::string> v = hdf5::read_string_attribute(group_, name);
    return v.ok() ? v.value() : (fail(v.status()), std::string{});
  }
  const Status& status() const { return status_; }

 private:
  void fail(const Status& s) {
    // Anything missing inside /derived means a damaged file, not a missing product.
    status_ = Status(StatusCode::kDataLoss, path_ + ": " + s.message());
  }
  hid_t group_;
  std::string path_;
  Status status_;
};

std::optional<double> from_nan(double v) {
  return std::isnan(v) ? std::nullopt : std::optional<double>(v);
}

Vec3 vec3(const std::vector<double>& v, std::size_t row = 0) {
  return {v[3 * row], v[3 * row + 1], v[3 * row + 2]};
}

FkPeak peak(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

Status read_excitations(hid_t derived, DerivedProducts& out) {
  Result<Handle> group = hdf5::open_group(derived, "excitations");
  if (!group.ok()) {
    return group.status();
  }
  for (const std::string& name : hdf5::members(group->get())) {
    Result<Handle> g = hdf5::open_group(group->get(), name);
    if (!g.ok()) {
      return g.status();
    }
    GroupReader r(g->get(), "/derived/excitations/" + name);
    ExcitationHistory e;
    e.name = r.text("name");
    e.time = r.doubles("time");
    e.value = r.doubles("value", e.time.size());
    // The load's units are those of its value dataset.
    Handle dataset(H5Dopen2(g->get(), "value", H5P_DEFAULT), H5Dclose);
    if (dataset.valid()) {
      Result<std::string> units = hdf5::read_string_attribute(dataset.get(), "units");
      e.units = units.ok() ? units.value() : "";
    }
    (void)H5Eclear2(H5E_DEFAULT);
    if (!r.status().ok()) {
      return r.status();
    }
    out.excitations.push_back(std::move(e));
  }
  return {};
}

Status read_arrivals(hid_t derived, DerivedProducts& out) {
  Result<Handle> group = hdf5::open_group(derived, "arrivals");
  if (!group.ok()) {
    return group.status().code() == StatusCode::kNotFound ? Status{} : group.status();
  }
  GroupReader r(group->get(), "/derived/arrivals");
  ArrivalSummary a;
  a.source = r.text("source");
  a.source_point = vec3(r.numbers("source_point", 3));
  a.first_motion_phase = r.text("first_motion_phase");
  a.p_wave_speed = r.number("p_wave_speed");
  a.s_wave_speed = r.number("s_wave_speed");
  a.rayleigh_speed = r.number("rayleigh_speed");
  a.first_motion_fraction = r.number("first_motion_fraction");
  a.group_arrival_fraction = r.number("group_arrival_fraction");
  a.source_first_motion = r.number("source_first_motion");
  a.source_group_arrival = r.number("source_group_arrival");
  const std::vector<std::string> names = r.strings("probe");
  const std::size_t n = names.size();
  const std::vector<double> position = r.doubles("position", 3 * n);
  const std::vector<double> distance = r.doubles("distance", n), phi = r.doubles("phi", n),
                            first = r.doubles("first_motion", n),
                            group_arrival = r.doubles("group_arrival", n),
                            tp = r.doubles("theory_p", n), ts = r.doubles("theory_s", n),
                            tr = r.doubles("theory_r", n),
                            first_error = r.doubles("first_motion_error", n),
                            group_error = r.doubles("group_arrival_error", n);
  if (!r.status().ok()) {
    return r.status();
  }
  for (std::size_t i = 0; i < n; ++i) {
    ProbeArrivals p;
    p.probe = names[i];
    p.position = vec3(position, i);
    p.distance = distance[i];
    p.phi_degrees = phi[i];
    p.first_motion = from_nan(first[i]);
    p.group_arrival = from_nan(group_arrival[i]);
    p.theory_p = tp[i];
    p.theory_s = ts[i];
    p.theory_r = tr[i];
    p.first_motion_error = from_nan(first_error[i]);
    p.group_arrival_error = from_nan(group_error[i]);
    a.probes.push_back(std::move(p));
  }
  out.arrivals = std::move(a);
  return {};
}

Status read_direction(hid_t derived, DerivedProducts& out) {
  Result<Handle> group = hdf5::open_group(derived, "direction");
  if (!group.ok()) {
    return group.status().code() == StatusCode::kNotFound ? Status{} : group.status();
  }
  GroupReader r(group->get(), "/derived/direction");
  DirectionAnalysis d;
  d.prefix = r.text("prefix");
  d.mean_speed = r.number("mean_speed");
  d.theory_speed = r.number("theory_speed");
  d.largest_deviation = r.number("largest_deviation");
  const std::vector<std::string> names = r.strings("probe");
  const std::size_t n = names.size();
  const std::vector<double> phi = r.doubles("phi", n), distance = r.doubles("distance", n),
                            travel = r.doubles("travel_time", n), speed = r.doubles("speed", n),
                            normalised = r.doubles("normalised", n);
  if (!r.status().ok()) {
    return r.status();
  }
  for (std::size_t i = 0; i < n; ++i) {
    d.samples.push_back({names[i], phi[i], distance[i], travel[i], speed[i], normalised[i]});
  }
  out.direction = std::move(d);
  return {};
}

Status read_fk(hid_t derived, DerivedProducts& out) {
  Result<Handle> group = hdf5::open_group(derived, "fk");
  if (!group.ok()) {
    return group.status();
  }
  for (const std::string& name : hdf5::members(group->get())) {
    Result<Handle> g = hdf5::open_group(group->get(), name);
    if (!g.ok()) {
      return g.status();
    }
    GroupReader r(g->get(), "/derived/fk/" + name);
    FkMap m;
    m.line = name;
    m.frequency_step = r.number("frequency_step");
    m.wavenumber_step = r.number("wavenumber_step");
    m.time_step = r.number("time_step");
    m.spacing = r.number("spacing");
    m.samples = static_cast<std::size_t>(r.number("samples"));
    m.points = static_cast<std::size_t>(r.number("points"));
    m.theory = {r.number("p_wave_speed"), r.number("s_wave_speed"), r.number("rayleigh_speed")};
    m.peak = peak(r.numbers("peak", 3));
    m.line_peaks = {peak(r.numbers("peak_p", 3)), peak(r.numbers("peak_s", 3)),
                    peak(r.numbers("peak_r", 3))};
    m.frequency = r.doubles("frequency");
    m.wavenumber = r.doubles("wavenumber");
    m.amplitude = r.doubles("amplitude", m.frequency.size() * m.wavenumber.size());
    if (!r.status().ok()) {
      return r.status();
    }
    out.fk_maps.push_back(std::move(m));
  }
  return {};
}

}  // namespace

Result<DerivedProducts> read_derived(const fs::path& file) {
  auto about = [&file](const Status& s) {
    return Status(s.code(), "result file " + file.string() + ": " + s.message());
  };
  Result<Handle> handle = hdf5::open_result_read_only(file);
  if (!handle.ok()) {
    return about(handle.status());
  }
  Result<Handle> derived = hdf5::open_group(handle->get(), "derived");
  if (!derived.ok()) {
    return about(
        derived.status().code() == StatusCode::kNotFound
            ? Status(StatusCode::kNotFound, "no /derived group (written before it existed?)")
            : derived.status());
  }
  DerivedProducts out;
  GroupReader notes(derived->get(), "/derived");
  out.notes = notes.strings("notes");
  Status status = notes.status();
  for (auto read : {read_excitations, read_arrivals, read_direction, read_fk}) {
    if (status.ok()) {
      status = read(derived->get(), out);
    }
  }
  if (!status.ok()) {
    return about(status.code() == StatusCode::kNotFound
                     ? Status(StatusCode::kDataLoss, "/derived is incomplete: " + status.message())
                     : status);
  }
  return out;
}

}  // namespace ldem
