// SPDX-License-Identifier: Apache-2.0
#include "io/result_overview.hpp"

#include "io/derived_reader.hpp"
#include "io/hdf5_access.hpp"

namespace ldem {
namespace {

using hdf5::Handle;

/// A numeric attribute of `group`, 0 when the group or attribute is missing
/// (the overview shows what is there).
double number_or_zero(hid_t file, const char* group, const char* name) {
  Result<Handle> g = hdf5::open_group(file, group);
  if (!g.ok()) {
    return 0;
  }
  Result<double> v = hdf5::read_number_attribute(g->get(), name);
  return v.ok() ? v.value() : 0;
}

std::string text_or_empty(hid_t object, const char* name) {
  Result<std::string> v = hdf5::read_string_attribute(object, name);
  return v.ok() ? v.value() : std::string();
}

std::vector<std::string> members_of(hid_t file, const char* group) {
  Result<Handle> g = hdf5::open_group(file, group);
  return g.ok() ? hdf5::members(g->get()) : std::vector<std::string>{};
}

}  // namespace

Result<ResultOverview> read_result_overview(const std::filesystem::path& file) {
  Result<Handle> handle = hdf5::open_result_read_only(file);
  if (!handle.ok()) {
    return Status(handle.status().code(),
                  "result file " + file.string() + ": " + handle.status().message());
  }
  const hid_t f = handle->get();
  ResultOverview o;
  o.scenario_name = text_or_empty(f, "scenario_name");
  o.software_version = text_or_empty(f, "software_version");
  o.created = text_or_empty(f, "created");
  o.nodes = number_or_zero(f, "model", "nodes");
  o.bars = number_or_zero(f, "model", "bars");
  o.steps = number_or_zero(f, "model", "steps");
  o.dt = number_or_zero(f, "run", "dt");
  o.end_time = number_or_zero(f, "run", "end_time");
  o.wall_seconds = number_or_zero(f, "run", "wall_seconds");
  o.threads = number_or_zero(f, "run", "threads");
  o.max_relative_residual = number_or_zero(f, "run", "max_relative_residual");
  o.probes = members_of(f, "probes");
  for (const std::string& name : members_of(f, "lines")) {
    std::vector<hsize_t> dims;
    (void)hdf5::read_doubles(f, "lines/" + name + "/node_kind", &dims);
    o.lines.push_back({name, dims.empty() ? 0 : dims[0]});
  }
  if (Result<std::vector<double>> t = hdf5::read_doubles(f, "snapshots/time"); t.ok()) {
    o.snapshot_times = std::move(t).value();
  }
  o.has_damage = hdf5::exists(f, "damage");
  handle->close();

  Result<DerivedProducts> derived = read_derived(file);
  if (derived.ok()) {
    o.derived = std::move(derived).value();
  } else if (derived.status().code() == StatusCode::kNotFound) {
    o.derived_missing = "no /derived group (the file was written before derived products existed)";
  } else {
    return derived.status();
  }
  return o;
}

}  // namespace ldem
