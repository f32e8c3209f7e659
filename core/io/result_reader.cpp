// SPDX-License-Identifier: Apache-2.0
// Reads back parts of a result file (docs/results.md) through io/hdf5_access;
// every message names the file and the object.
#include "io/result_reader.hpp"

#include <string>
#include <utility>

#include "io/hdf5_access.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

using hdf5::Handle;

// In an expected shape: any extent.
constexpr hsize_t kAnyExtent = static_cast<hsize_t>(-1);

/// Prefixes a failure with the file it concerns.
Status about(const fs::path& file, const Status& status) {
  return Status(status.code(), "result file " + file.string() + ": " + status.message());
}

Status data_loss(const fs::path& file, const std::string& what) {
  return about(file, Status(StatusCode::kDataLoss, what));
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::string text = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) {
    text +=
        (i ? ", " : "") + (dims[i] == kAnyExtent ? std::string("any") : std::to_string(dims[i]));
  }
  return text + ")";
}

/// Reads the numeric dataset `path` whole as doubles, checking its shape: a
/// dimension of kAnyExtent in `expected` takes what the file has; the shape
/// read is left in `dims`.
Status read_shaped(hid_t file_id, const fs::path& file, const std::string& path,
                   const std::vector<hsize_t>& expected, std::vector<hsize_t>& dims,
                   std::vector<double>& values) {
  Result<std::vector<double>> read = hdf5::read_doubles(file_id, path, &dims);
  if (!read.ok()) {
    return read.status().code() == StatusCode::kNotFound
               ? data_loss(file, "dataset " + path + " is missing")
               : data_loss(file, read.status().message());
  }
  bool shape_ok = dims.size() == expected.size();
  for (std::size_t i = 0; shape_ok && i < dims.size(); ++i) {
    shape_ok = expected[i] == kAnyExtent || expected[i] == dims[i];
  }
  if (!shape_ok) {
    return data_loss(file, "dataset " + path + " has shape " + shape_text(dims) + ", expected " +
                               shape_text(expected));
  }
  values = std::move(read).value();
  return {};
}

Result<Handle> open(const fs::path& file) {
  Result<Handle> handle = hdf5::open_result_read_only(file);
  if (!handle.ok()) return about(file, handle.status());
  return handle;
}

// A line's or probe's name: one path component.
Status check_record_name(const std::string& kind, std::string_view name) {
  if (name.empty() || name.find('/') != std::string_view::npos) {
    return Status(StatusCode::kInvalidArgument,
                  kind + " name \"" + std::string(name) + "\" must be non-empty and without '/'");
  }
  return {};
}

// Whether the open file has /<plural>/<name>: kNotFound otherwise, listing the
// records of that kind it has.
Status find_record(hid_t f, const fs::path& file, const std::string& kind,
                   const std::string& plural, std::string_view name) {
  const std::string top = "/" + plural, group = top + "/" + std::string(name);
  Result<Handle> all = hdf5::open_group(f, top);
  if (!all.ok()) {
    return about(file, Status(StatusCode::kNotFound,
                              "has no " + top + " group, so no " + kind + " " + std::string(name)));
  }
  if (hdf5::exists(f, group)) return {};
  std::string names;
  for (const std::string& member : hdf5::members(all->get())) {
    names += (names.empty() ? "" : ", ") + member;
  }
  return about(file, Status(StatusCode::kNotFound,
                            "has no " + kind + " " + std::string(name) + " (" + group + "); its " +
                                plural + ": " + (names.empty() ? std::string("none") : names)));
}

}  // namespace

Result<LineRecord> read_line(const fs::path& file, std::string_view line) {
  LDEM_RETURN_IF_ERROR(check_record_name("line", line));
  Result<Handle> handle = open(file);
  if (!handle.ok()) return handle.status();
  const hid_t f = handle->get();
  const std::string group = "/lines/" + std::string(line);
  LDEM_RETURN_IF_ERROR(find_record(f, file, "line", "lines", line));

  LineRecord record;
  record.name = std::string(line);
  std::vector<hsize_t> dims;
  std::vector<double> positions, requested, displacement, velocity;
  LDEM_RETURN_IF_ERROR(read_shaped(f, file, group + "/time", {kAnyExtent}, dims, record.time));
  const hsize_t samples = dims[0];
  LDEM_RETURN_IF_ERROR(
      read_shaped(f, file, group + "/positions", {kAnyExtent, 3}, dims, positions));
  const hsize_t points = dims[0];
  LDEM_RETURN_IF_ERROR(
      read_shaped(f, file, group + "/requested_points", {points, 3}, dims, requested));
  LDEM_RETURN_IF_ERROR(
      read_shaped(f, file, group + "/displacement", {samples, points, 3}, dims, displacement));
  LDEM_RETURN_IF_ERROR(
      read_shaped(f, file, group + "/velocity", {samples, points, 3}, dims, velocity));
  record.nodes.resize(points);
  for (std::size_t p = 0; p < points; ++p) {
    record.nodes[p].position = {positions[3 * p], positions[3 * p + 1], positions[3 * p + 2]};
    record.nodes[p].requested = {requested[3 * p], requested[3 * p + 1], requested[3 * p + 2]};
  }
  record.displacement.resize(displacement.size() / 3);
  record.velocity.resize(velocity.size() / 3);
  for (std::size_t i = 0; i < record.displacement.size(); ++i) {
    record.displacement[i] = {displacement[3 * i], displacement[3 * i + 1],
                              displacement[3 * i + 2]};
    record.velocity[i] = {velocity[3 * i], velocity[3 * i + 1], velocity[3 * i + 2]};
  }
  return record;
}

Result<ProbeRecord> read_probe(const fs::path& file, std::string_view probe) {
  LDEM_RETURN_IF_ERROR(check_record_name("probe", probe));
  Result<Handle> handle = open(file);
  if (!handle.ok()) return handle.status();
  const hid_t f = handle->get();
  const std::string group = "/probes/" + std::string(probe);
  LDEM_RETURN_IF_ERROR(find_record(f, file, "probe", "probes", probe));
  ProbeRecord record;
  record.name = std::string(probe);
  Result<Handle> g = hdf5::open_group(f, group);
  if (!g.ok()) return data_loss(file, g.status().message());
  Result<std::vector<double>> position = hdf5::read_numbers_attribute(g->get(), "position");
  if (!position.ok() || position->size() != 3) {
    return data_loss(file, group + " has no 3-vector attribute position");
  }
  const std::vector<double>& at = position.value();
  record.node.position = {at[0], at[1], at[2]};
  std::vector<hsize_t> dims;
  LDEM_RETURN_IF_ERROR(read_shaped(f, file, group + "/time", {kAnyExtent}, dims, record.time));
  const hsize_t samples = dims[0];
  auto rows = [&](const char* name, std::vector<std::array<double, 3>>& out) -> Status {
    std::vector<double> values;
    LDEM_RETURN_IF_ERROR(read_shaped(f, file, group + "/" + name, {samples, 3}, dims, values));
    out.resize(samples);
    for (std::size_t i = 0; i < samples; ++i) {
      out[i] = {values[3 * i], values[3 * i + 1], values[3 * i + 2]};
    }
    return {};
  };
  LDEM_RETURN_IF_ERROR(rows("displacement", record.displacement));
  LDEM_RETURN_IF_ERROR(rows("velocity", record.velocity));
  if (hdf5::exists(f, group + "/acceleration")) {
    LDEM_RETURN_IF_ERROR(rows("acceleration", record.acceleration));
  }
  return record;
}

Result<std::vector<std::string>> record_names(const fs::path& file, std::string_view group) {
  Result<Handle> handle = open(file);
  if (!handle.ok()) return handle.status();
  const std::string path = "/" + std::string(group);
  if (!hdf5::exists(handle->get(), path)) return std::vector<std::string>{};
  Result<Handle> g = hdf5::open_group(handle->get(), path);
  if (!g.ok()) return data_loss(file, g.status().message());
  return hdf5::members(g->get());
}

Result<EnergySeries> read_energy(const fs::path& file) {
  Result<Handle> handle = open(file);
  if (!handle.ok()) return handle.status();
  const hid_t f = handle->get();
  EnergySeries energy;
  std::vector<hsize_t> dims;
  LDEM_RETURN_IF_ERROR(read_shaped(f, file, "/energy/time", {kAnyExtent}, dims, energy.time));
  const hsize_t samples = dims[0];
  for (const EnergyField& field : kEnergyFields) {
    if (field.values == &EnergySeries::time) continue;
    LDEM_RETURN_IF_ERROR(read_shaped(f, file, std::string("/energy/") + field.name, {samples}, dims,
                                     energy.*field.values));
  }
  return energy;
}

Result<std::vector<Vec3>> read_broken_bar_midpoints(const fs::path& file) {
  Result<Handle> handle = open(file);
  if (!handle.ok()) return handle.status();
  const hid_t f = handle->get();
  if (!hdf5::exists(f, "/damage")) return std::vector<Vec3>{};
  std::vector<hsize_t> dims;
  std::vector<double> broken, midpoints;
  LDEM_RETURN_IF_ERROR(read_shaped(f, file, "/damage/broken", {kAnyExtent}, dims, broken));
  LDEM_RETURN_IF_ERROR(
      read_shaped(f, file, "/damage/midpoint", {broken.size(), 3}, dims, midpoints));
  std::vector<Vec3> out;
  for (std::size_t b = 0; b < broken.size(); ++b) {
    if (broken[b] != 0)
      out.push_back({midpoints[3 * b], midpoints[3 * b + 1], midpoints[3 * b + 2]});
  }
  return out;
}

Result<std::string> read_scenario_text(const fs::path& file) {
  Result<Handle> handle = open(file);
  if (!handle.ok()) return handle.status();
  Result<std::vector<std::string>> text = hdf5::read_strings(handle->get(), "/scenario/text");
  if (!text.ok() || text->size() != 1) {
    return data_loss(file, "dataset /scenario/text is missing or not one string");
  }
  return std::move(text.value()[0]);
}

Result<double> read_model_attribute(const fs::path& file, std::string_view name) {
  Result<Handle> handle = open(file);
  if (!handle.ok()) return handle.status();
  Result<Handle> model = hdf5::open_group(handle->get(), "/model");
  if (!model.ok()) {
    return model.status().code() == StatusCode::kNotFound
               ? data_loss(file, "group /model is missing")
               : data_loss(file, model.status().message());
  }
  const std::string attribute(name);
  Result<double> value = hdf5::read_number_attribute(model->get(), attribute.c_str());
  if (!value.ok()) {
    const std::string what = "attribute /model " + attribute;
    return value.status().code() == StatusCode::kNotFound
               ? about(file, Status(StatusCode::kNotFound, what + " does not exist"))
               : data_loss(file, what + " is not a single number: " + value.status().message());
  }
  return value;
}

}  // namespace ldem
