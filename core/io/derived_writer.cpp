// SPDX-License-Identifier: Apache-2.0
#include "io/derived_writer.hpp"

#include <cmath>
#include <limits>

#include "io/hdf5_access.hpp"

namespace ldem {
namespace {

using hdf5::Handle;

double or_nan(const std::optional<double>& value) {
  return value ? *value : std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> xyz(const Vec3& v) { return {v.x, v.y, v.z}; }

std::vector<double> peak_triple(const FkPeak& p) {
  return {p.frequency, p.wavenumber, p.amplitude};
}

bool usable_group_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos;
}

Status write_excitations(hid_t derived, const std::vector<ExcitationHistory>& excitations) {
  Result<Handle> group = hdf5::create_group(derived, "excitations");
  if (!group.ok()) {
    return group.status();
  }
  for (std::size_t i = 0; i < excitations.size(); ++i) {
    const ExcitationHistory& e = excitations[i];
    const std::string name = usable_group_name(e.name) ? e.name : "excitation_" + std::to_string(i);
    Result<Handle> g = hdf5::create_group(group->get(), name);
    if (!g.ok()) {
      return g.status();
    }
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g->get(), "name", e.name));
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g->get(), "time", e.time, {e.time.size()}, "s"));
    LDEM_RETURN_IF_ERROR(
        hdf5::write_doubles(g->get(), "value", e.value, {e.value.size()}, e.units.c_str()));
  }
  return {};
}

Status write_arrivals(hid_t derived, const ArrivalSummary& a) {
  Result<Handle> group = hdf5::create_group(derived, "arrivals");
  if (!group.ok()) {
    return group.status();
  }
  const hid_t g = group->get();
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "source", a.source));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "source_point", xyz(a.source_point)));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "first_motion_phase", a.first_motion_phase));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "p_wave_speed", a.p_wave_speed));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "s_wave_speed", a.s_wave_speed));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "rayleigh_speed", a.rayleigh_speed));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "first_motion_fraction", a.first_motion_fraction));
  LDEM_RETURN_IF_ERROR(
      hdf5::write_attribute(g, "group_arrival_fraction", a.group_arrival_fraction));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "source_first_motion", a.source_first_motion));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "source_group_arrival", a.source_group_arrival));

  const hsize_t n = a.probes.size();
  std::vector<std::string> names;
  std::vector<double> position, distance, phi, first, group_arrival, tp, ts, tr, first_error,
      group_error;
  for (const ProbeArrivals& p : a.probes) {
    names.push_back(p.probe);
    position.insert(position.end(), {p.position.x, p.position.y, p.position.z});
    distance.push_back(p.distance);
    phi.push_back(p.phi_degrees);
    first.push_back(or_nan(p.first_motion));
    group_arrival.push_back(or_nan(p.group_arrival));
    tp.push_back(p.theory_p);
    ts.push_back(p.theory_s);
    tr.push_back(p.theory_r);
    first_error.push_back(or_nan(p.first_motion_error));
    group_error.push_back(or_nan(p.group_arrival_error));
  }
  LDEM_RETURN_IF_ERROR(hdf5::write_strings(g, "probe", names));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "position", position, {n, 3}, "m"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "distance", distance, {n}, "m"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "phi", phi, {n}, "deg"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "first_motion", first, {n}, "s"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "group_arrival", group_arrival, {n}, "s"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "theory_p", tp, {n}, "s"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "theory_s", ts, {n}, "s"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "theory_r", tr, {n}, "s"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "first_motion_error", first_error, {n}, "1"));
  return hdf5::write_doubles(g, "group_arrival_error", group_error, {n}, "1");
}

Status write_direction(hid_t derived, const DirectionAnalysis& d) {
  Result<Handle> group = hdf5::create_group(derived, "direction");
  if (!group.ok()) {
    return group.status();
  }
  const hid_t g = group->get();
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "prefix", d.prefix));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "mean_speed", d.mean_speed));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "theory_speed", d.theory_speed));
  LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "largest_deviation", d.largest_deviation));
  const hsize_t n = d.samples.size();
  std::vector<std::string> names;
  std::vector<double> phi, distance, travel, speed, normalised;
  for (const DirectionSample& s : d.samples) {
    names.push_back(s.probe);
    phi.push_back(s.phi_degrees);
    distance.push_back(s.distance);
    travel.push_back(s.travel_time);
    speed.push_back(s.speed);
    normalised.push_back(s.normalised);
  }
  LDEM_RETURN_IF_ERROR(hdf5::write_strings(g, "probe", names));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "phi", phi, {n}, "deg"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "distance", distance, {n}, "m"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "travel_time", travel, {n}, "s"));
  LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "speed", speed, {n}, "m/s"));
  return hdf5::write_doubles(g, "normalised", normalised, {n}, "1");
}

Status write_fk(hid_t derived, const std::vector<FkMap>& maps) {
  Result<Handle> group = hdf5::create_group(derived, "fk");
  if (!group.ok()) {
    return group.status();
  }
  for (const FkMap& m : maps) {
    Result<Handle> line = hdf5::create_group(group->get(), m.line);
    if (!line.ok()) {
      return line.status();
    }
    const hid_t g = line->get();
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "frequency_step", m.frequency_step));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "wavenumber_step", m.wavenumber_step));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "time_step", m.time_step));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "spacing", m.spacing));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "samples", double(m.samples)));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "points", double(m.points)));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "p_wave_speed", m.theory.p_wave_speed));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "s_wave_speed", m.theory.s_wave_speed));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "rayleigh_speed", m.theory.rayleigh_speed));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "peak", peak_triple(m.peak)));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "peak_p", peak_triple(m.line_peaks[0])));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "peak_s", peak_triple(m.line_peaks[1])));
    LDEM_RETURN_IF_ERROR(hdf5::write_attribute(g, "peak_r", peak_triple(m.line_peaks[2])));
    LDEM_RETURN_IF_ERROR(
        hdf5::write_doubles(g, "frequency", m.frequency, {m.frequency.size()}, "Hz"));
    LDEM_RETURN_IF_ERROR(
        hdf5::write_doubles(g, "wavenumber", m.wavenumber, {m.wavenumber.size()}, "1/m"));
    LDEM_RETURN_IF_ERROR(hdf5::write_doubles(g, "amplitude", m.amplitude,
                                             {m.frequency.size(), m.wavenumber.size()}, "m"));
  }
  return {};
}

}  // namespace

Status write_derived(hid_t file, const DerivedProducts& derived) {
  Result<Handle> group = hdf5::create_group(file, "derived");
  if (!group.ok()) {
    return group.status();
  }
  const hid_t g = group->get();
  LDEM_RETURN_IF_ERROR(hdf5::write_strings(g, "notes", derived.notes));
  LDEM_RETURN_IF_ERROR(write_excitations(g, derived.excitations));
  if (derived.arrivals) {
    LDEM_RETURN_IF_ERROR(write_arrivals(g, *derived.arrivals));
  }
  if (derived.direction) {
    LDEM_RETURN_IF_ERROR(write_direction(g, *derived.direction));
  }
  return write_fk(g, derived.fk_maps);
}

}  // namespace ldem
