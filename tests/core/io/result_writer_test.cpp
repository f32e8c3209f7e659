// SPDX-License-Identifier: Apache-2.0
// ResultWriter: what is written reads back equal with the HDF5 C API, and the
// file appears under its final name only when finished (SPEC 5).
#include "io/result_writer.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "lattice/lattice.hpp"
#include "model/model.hpp"
#include "recorders/records.hpp"
#include "support/hdf5_compare.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

// --- Reading helpers (HDF5 C API; ids are closed by the guards). -------------

struct Id {
  hid_t id;
  herr_t (*closer)(hid_t);
  ~Id() {
    if (id >= 0) {
      closer(id);
    }
  }
  operator hid_t() const { return id; }  // NOLINT(google-explicit-constructor)
};

std::vector<hsize_t> dims_of(hid_t file, const char* path) {
  Id dataset{H5Dopen2(file, path, H5P_DEFAULT), H5Dclose};
  EXPECT_GE(dataset.id, 0) << path;
  Id space{H5Dget_space(dataset), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) {
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  }
  return dims;
}

template <typename T>
std::vector<T> read_all(hid_t file, const char* path, hid_t memory_type) {
  Id dataset{H5Dopen2(file, path, H5P_DEFAULT), H5Dclose};
  EXPECT_GE(dataset.id, 0) << path;
  Id space{H5Dget_space(dataset), H5Sclose};
  std::vector<T> values(H5Sget_simple_extent_npoints(space));
  if (!values.empty()) {
    EXPECT_GE(H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
  }
  return values;
}

std::vector<double> read_doubles(hid_t file, const char* path) {
  return read_all<double>(file, path, H5T_NATIVE_DOUBLE);
}

std::vector<std::string> read_strings(hid_t file, const char* path) {
  Id dataset{H5Dopen2(file, path, H5P_DEFAULT), H5Dclose};
  EXPECT_GE(dataset.id, 0) << path;
  Id space{H5Dget_space(dataset), H5Sclose};
  Id type{H5Dget_type(dataset), H5Tclose};
  EXPECT_GT(H5Tis_variable_str(type), 0) << path;
  std::vector<char*> raw(H5Sget_simple_extent_npoints(space));
  std::vector<std::string> values;
  if (!raw.empty()) {
    EXPECT_GE(H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw.data()), 0);
    for (char* s : raw) {
      values.emplace_back(s);
    }
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, raw.data());
  }
  return values;
}

std::string string_attribute(hid_t file, const char* object, const char* name) {
  Id attribute{H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  EXPECT_GE(attribute.id, 0) << object << " @" << name;
  Id type{H5Aget_type(attribute), H5Tclose};
  EXPECT_GT(H5Tis_variable_str(type), 0) << object << " @" << name;
  char* raw = nullptr;
  EXPECT_GE(H5Aread(attribute, type, &raw), 0);
  std::string value = raw != nullptr ? raw : "";
  H5free_memory(raw);
  return value;
}

template <typename T>
std::vector<T> numeric_attribute(hid_t file, const char* object, const char* name,
                                 hid_t memory_type) {
  Id attribute{H5Aopen_by_name(file, object, name, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  EXPECT_GE(attribute.id, 0) << object << " @" << name;
  Id space{H5Aget_space(attribute), H5Sclose};
  std::vector<T> values(H5Sget_simple_extent_npoints(space));
  EXPECT_GE(H5Aread(attribute, memory_type, values.data()), 0);
  return values;
}

double double_attribute(hid_t file, const char* object, const char* name) {
  const std::vector<double> v = numeric_attribute<double>(file, object, name, H5T_NATIVE_DOUBLE);
  EXPECT_EQ(v.size(), 1u);
  return v.empty() ? 0 : v[0];
}

std::uint64_t u64_attribute(hid_t file, const char* object, const char* name) {
  const std::vector<std::uint64_t> v =
      numeric_attribute<std::uint64_t>(file, object, name, H5T_NATIVE_UINT64);
  EXPECT_EQ(v.size(), 1u);
  return v.empty() ? 0 : v[0];
}

std::string units(hid_t file, const char* dataset) {
  return string_attribute(file, dataset, "units");
}

bool is_chunked_and_deflated(hid_t file, const char* path) {
  Id dataset{H5Dopen2(file, path, H5P_DEFAULT), H5Dclose};
  Id dcpl{H5Dget_create_plist(dataset), H5Pclose};
  if (H5Pget_layout(dcpl) != H5D_CHUNKED) {
    return false;
  }
  unsigned flags = 0;
  size_t cd_count = 1;
  unsigned level = 0;
  unsigned config = 0;
  return H5Pget_filter_by_id2(dcpl, H5Z_FILTER_DEFLATE, &flags, &cd_count, &level, 0, nullptr,
                              &config) >= 0 &&
         level == 1 &&
         H5Pget_filter_by_id2(dcpl, H5Z_FILTER_SHUFFLE, &flags, &cd_count, &level, 0, nullptr,
                              &config) >= 0;
}

std::vector<double> flat(const std::vector<std::array<double, 3>>& rows) {
  std::vector<double> out;
  for (const auto& r : rows) {
    out.insert(out.end(), r.begin(), r.end());
  }
  return out;
}

// --- Fixtures. ----------------------------------------------------------------

/// A 2 x 1 x 1 cell model of one material.
Model tiny_model() {
  Model model;
  model.name = "tiny";
  model.domain.origin = {1.0, 2.0, 3.0};
  model.domain.nx = 2;
  model.domain.ny = 1;
  model.domain.nz = 1;
  model.domain.cell_size = 0.5;
  MaterialModel rock;
  rock.name = "rock";
  rock.young_modulus = 1e9;
  rock.poisson_ratio = 0.25;
  rock.density = 2000;
  rock.damping_ratio = 0.01;
  model.materials = {rock};
  model.cell_material = {0, 0};
  model.faces = {BoundaryKind::Free, BoundaryKind::Free,  BoundaryKind::Free,
                 BoundaryKind::Free, BoundaryKind::Fixed, BoundaryKind::Free};
  model.reference_frequency = 10;
  model.end_time = 1e-3;
  model.scenario_text = "name: \"tiny\"\ndomain { cell_size: 0.5 }\n";
  model.report.cells = 2;
  model.report.nodes = 14;
  model.report.bars = 36;
  model.report.dt = 1e-5;
  model.report.dt_limit = 1.2e-5;
  model.report.steps = 100;
  model.report.lambda_min = 8.5;
  model.report.cells_per_wavelength = 17;
  model.report.memory_estimate_bytes = 123456;
  model.report.warnings = {"first warning", "second warning"};
  return model;
}

Snapshot make_snapshot(const Lattice& lattice, int s) {
  Snapshot snapshot;
  snapshot.time = 1e-4 * (s + 1);
  snapshot.step = 10 * (s + 1);
  const std::size_t corners = 3 * lattice.grid.corner_count();
  const std::size_t centres = 3 * lattice.grid.centre_count();
  for (std::size_t v = 0; v < corners; ++v) {
    snapshot.corner_displacement.push_back(s + 0.001 * v);
    snapshot.corner_velocity.push_back(-s - 0.002 * v);
  }
  for (std::size_t v = 0; v < centres; ++v) {
    snapshot.centre_displacement.push_back(100 * s + 0.01 * v);
    snapshot.centre_velocity.push_back(-100 * s - 0.02 * v);
  }
  return snapshot;
}

RunRecords make_records(const Lattice& lattice) {
  RunRecords records;
  for (int n = 0; n < 3; ++n) {
    records.energy.time.push_back(5e-6 + 1e-5 * n);
    records.energy.kinetic.push_back(1.0 + n);
    records.energy.elastic.push_back(2.0 + n);
    records.energy.damping.push_back(0.1 * n);
    records.energy.absorbed.push_back(0.01 * n);
    records.energy.fracture.push_back(0.001 * n);
    records.energy.external_work.push_back(3.0 + 2.11 * n);
    records.energy.residual.push_back(1e-9 * n);
  }
  ProbeRecord probe;
  probe.name = "receiver";
  probe.node.node = {NodeKind::Corner, 2, 0, 1};
  probe.node.position = lattice.position(probe.node.node);
  probe.node.requested = {1.98, 2.01, 3.49};
  for (int n = 0; n < 4; ++n) {
    probe.time.push_back(1e-5 * n);
    probe.displacement.push_back({0.1 * n, 0.2 * n, 0.3 * n});
    probe.velocity.push_back({-1.0 * n, -2.0 * n, -3.0 * n});
    probe.acceleration.push_back({5.0 * n, 6.0 * n, 7.0 * n});
  }
  records.probes.push_back(probe);

  LineRecord line;
  line.name = "surface";
  line.nodes.push_back({{NodeKind::Corner, 0, 0, 1}, {}, {1.0, 2.0, 3.5}});
  line.nodes.push_back({{NodeKind::Centre, 0, 0, 0}, {}, {1.3, 2.2, 3.3}});
  line.nodes.push_back({{NodeKind::Corner, 2, 1, 1}, {}, {2.0, 2.5, 3.5}});
  for (RecordedNode& node : line.nodes) {
    node.position = lattice.position(node.node);
  }
  for (int n = 0; n < 2; ++n) {
    line.time.push_back(2e-5 * n);
    for (int p = 0; p < 3; ++p) {
      line.displacement.push_back({1.0 * n + p, 10.0 * n + p, 100.0 * n + p});
      line.velocity.push_back({-1.0 * n - p, -10.0 * n - p, -100.0 * n - p});
    }
  }
  records.lines.push_back(line);
  return records;
}

RunInfo make_info() {
  RunInfo info;
  info.dt = 1e-5;
  info.dt_limit = 1.2e-5;
  info.steps = 100;
  info.end_time = 1e-3;
  info.wall_seconds = 0.25;
  info.threads = 4;
  info.bar_updates_per_second = 3.5e8;
  info.max_relative_residual = 2e-7;
  info.geometry = "nonlinear";
  return info;
}

// The name of the dimension scale attached to dimension `dim` of a dataset,
// "" when none is.
std::string scale_of(hid_t file, const std::string& dataset, unsigned dim) {
  Id d{H5Dopen2(file, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  const std::vector<std::string> names = testing::detail::scale_names(d, dim);
  return names.empty() ? "" : names.front();
}

class ResultWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("ldem_result_writer_test_" + std::to_string(::getpid()) +
                                        "_" + std::to_string(counter++) + "_" + test->name());
    fs::remove_all(dir_);
    ASSERT_TRUE(fs::create_directories(dir_));
    model_ = tiny_model();
    lattice_ = assemble(model_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path dir_;
  Model model_;
  Lattice lattice_;
};

// --- Tests. -------------------------------------------------------------------

TEST_F(ResultWriterTest, WrittenValuesReadBackEqualWithTheirShapesAndUnits) {
  const fs::path path = dir_ / "result.h5";
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  const Snapshot s0 = make_snapshot(lattice_, 0);
  const Snapshot s1 = make_snapshot(lattice_, 1);
  ASSERT_TRUE(writer.value()->write_snapshot(s0).ok());
  ASSERT_TRUE(writer.value()->write_snapshot(s1).ok());
  EXPECT_EQ(writer.value()->snapshot_count(), 2u);
  const RunRecords records = make_records(lattice_);
  const RunInfo info = make_info();
  const Status finished = writer.value()->finish(info, records, {});
  ASSERT_TRUE(finished.ok()) << finished.to_string();
  writer.value().reset();
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(fs::path(path.string() + ".partial")));

  Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(file.id, 0);

  // Root and header groups.
  EXPECT_EQ(string_attribute(file, "/", "software"), "ldem");
  EXPECT_EQ(string_attribute(file, "/", "software_version"), LDEM_VERSION);
  EXPECT_EQ(string_attribute(file, "/", "scenario_name"), "tiny");
  const std::string created = string_attribute(file, "/", "created");
  ASSERT_EQ(created.size(), 20u) << created;
  EXPECT_EQ(created[4], '-');
  EXPECT_EQ(created[10], 'T');
  EXPECT_EQ(created.back(), 'Z');
  EXPECT_EQ(numeric_attribute<std::uint32_t>(file, "/", "format_version", H5T_NATIVE_UINT32),
            std::vector<std::uint32_t>{1});
  EXPECT_EQ(dims_of(file, "/scenario/text"), std::vector<hsize_t>{});
  {
    Id dataset{H5Dopen2(file, "/scenario/text", H5P_DEFAULT), H5Dclose};
    Id type{H5Dget_type(dataset), H5Tclose};
    char* raw = nullptr;
    ASSERT_GE(H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &raw), 0);
    EXPECT_EQ(std::string(raw), model_.scenario_text);
    H5free_memory(raw);
  }
  EXPECT_EQ(u64_attribute(file, "/model", "cells"), 2u);
  EXPECT_EQ(u64_attribute(file, "/model", "nodes"), 14u);
  EXPECT_EQ(u64_attribute(file, "/model", "bars"), 36u);
  EXPECT_EQ(u64_attribute(file, "/model", "steps"), 100u);
  EXPECT_EQ(u64_attribute(file, "/model", "memory_estimate_bytes"), 123456u);
  EXPECT_EQ(double_attribute(file, "/model", "dt"), 1e-5);
  EXPECT_EQ(double_attribute(file, "/model", "dt_limit"), 1.2e-5);
  EXPECT_EQ(double_attribute(file, "/model", "lambda_min"), 8.5);
  EXPECT_EQ(double_attribute(file, "/model", "cells_per_wavelength"), 17);
  EXPECT_EQ(read_strings(file, "/model/warnings"), model_.report.warnings);

  EXPECT_EQ(numeric_attribute<double>(file, "/lattice", "origin", H5T_NATIVE_DOUBLE),
            (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(double_attribute(file, "/lattice", "cell_size"), 0.5);
  EXPECT_EQ(numeric_attribute<std::uint32_t>(file, "/lattice", "cells", H5T_NATIVE_UINT32),
            (std::vector<std::uint32_t>{2, 1, 1}));
  EXPECT_EQ(dims_of(file, "/lattice/cell_material"), (std::vector<hsize_t>{1, 1, 2}));
  EXPECT_EQ(read_all<std::uint16_t>(file, "/lattice/cell_material", H5T_NATIVE_UINT16),
            model_.cell_material);
  EXPECT_EQ(read_strings(file, "/lattice/materials/name"), std::vector<std::string>{"rock"});
  EXPECT_EQ(read_doubles(file, "/lattice/materials/young_modulus"), std::vector<double>{1e9});
  EXPECT_EQ(read_doubles(file, "/lattice/materials/poisson_ratio"), std::vector<double>{0.25});
  EXPECT_EQ(read_doubles(file, "/lattice/materials/density"), std::vector<double>{2000});
  EXPECT_EQ(read_doubles(file, "/lattice/materials/damping_ratio"), std::vector<double>{0.01});
  EXPECT_EQ(read_doubles(file, "/lattice/materials/dilatation_modulus"), std::vector<double>{0.0});
  EXPECT_EQ(units(file, "/lattice/materials/young_modulus"), "Pa");

  // Snapshots.
  EXPECT_EQ(read_doubles(file, "/snapshots/time"), (std::vector<double>{s0.time, s1.time}));
  EXPECT_EQ(read_all<std::uint64_t>(file, "/snapshots/step", H5T_NATIVE_UINT64),
            (std::vector<std::uint64_t>{10, 20}));
  EXPECT_EQ(dims_of(file, "/snapshots/corner_displacement"), (std::vector<hsize_t>{2, 2, 2, 3, 3}));
  EXPECT_EQ(dims_of(file, "/snapshots/centre_velocity"), (std::vector<hsize_t>{2, 1, 1, 2, 3}));
  auto concat = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> out = a;
    out.insert(out.end(), b.begin(), b.end());
    return out;
  };
  EXPECT_EQ(read_doubles(file, "/snapshots/corner_displacement"),
            concat(s0.corner_displacement, s1.corner_displacement));
  EXPECT_EQ(read_doubles(file, "/snapshots/corner_velocity"),
            concat(s0.corner_velocity, s1.corner_velocity));
  EXPECT_EQ(read_doubles(file, "/snapshots/centre_displacement"),
            concat(s0.centre_displacement, s1.centre_displacement));
  EXPECT_EQ(read_doubles(file, "/snapshots/centre_velocity"),
            concat(s0.centre_velocity, s1.centre_velocity));
  EXPECT_EQ(units(file, "/snapshots/corner_displacement"), "m");
  EXPECT_EQ(units(file, "/snapshots/centre_velocity"), "m/s");
  EXPECT_EQ(units(file, "/snapshots/time"), "s");
  EXPECT_TRUE(is_chunked_and_deflated(file, "/snapshots/corner_velocity"));

  // Energy.
  const EnergySeries& e = records.energy;
  EXPECT_EQ(dims_of(file, "/energy/time"), std::vector<hsize_t>{3});
  EXPECT_EQ(read_doubles(file, "/energy/time"), e.time);
  EXPECT_EQ(read_doubles(file, "/energy/kinetic"), e.kinetic);
  EXPECT_EQ(read_doubles(file, "/energy/elastic"), e.elastic);
  EXPECT_EQ(read_doubles(file, "/energy/damping"), e.damping);
  EXPECT_EQ(read_doubles(file, "/energy/absorbed"), e.absorbed);
  EXPECT_EQ(read_doubles(file, "/energy/external_work"), e.external_work);
  EXPECT_EQ(read_doubles(file, "/energy/residual"), e.residual);
  EXPECT_EQ(read_doubles(file, "/energy/fracture"), e.fracture);
  EXPECT_EQ(units(file, "/energy/time"), "s");
  EXPECT_EQ(units(file, "/energy/residual"), "J");
  EXPECT_TRUE(is_chunked_and_deflated(file, "/energy/kinetic"));

  // Probe.
  const ProbeRecord& p = records.probes[0];
  EXPECT_EQ(string_attribute(file, "/probes/receiver", "node_kind"), "corner");
  EXPECT_EQ(
      numeric_attribute<std::uint32_t>(file, "/probes/receiver", "node_index", H5T_NATIVE_UINT32),
      (std::vector<std::uint32_t>{2, 0, 1}));
  EXPECT_EQ(numeric_attribute<double>(file, "/probes/receiver", "position", H5T_NATIVE_DOUBLE),
            (std::vector<double>{2.0, 2.0, 3.5}));
  EXPECT_EQ(
      numeric_attribute<double>(file, "/probes/receiver", "requested_point", H5T_NATIVE_DOUBLE),
      (std::vector<double>{1.98, 2.01, 3.49}));
  EXPECT_EQ(read_doubles(file, "/probes/receiver/time"), p.time);
  EXPECT_EQ(dims_of(file, "/probes/receiver/displacement"), (std::vector<hsize_t>{4, 3}));
  EXPECT_EQ(read_doubles(file, "/probes/receiver/displacement"), flat(p.displacement));
  EXPECT_EQ(read_doubles(file, "/probes/receiver/velocity"), flat(p.velocity));
  EXPECT_EQ(units(file, "/probes/receiver/displacement"), "m");
  EXPECT_EQ(units(file, "/probes/receiver/velocity"), "m/s");
  EXPECT_EQ(read_doubles(file, "/probes/receiver/acceleration"), flat(p.acceleration));
  EXPECT_EQ(units(file, "/probes/receiver/acceleration"), "m/s^2");
  EXPECT_TRUE(is_chunked_and_deflated(file, "/probes/receiver/velocity"));

  // Line.
  const LineRecord& l = records.lines[0];
  EXPECT_EQ(read_doubles(file, "/lines/surface/time"), l.time);
  EXPECT_EQ(dims_of(file, "/lines/surface/positions"), (std::vector<hsize_t>{3, 3}));
  EXPECT_EQ(read_doubles(file, "/lines/surface/positions"),
            (std::vector<double>{1.0, 2.0, 3.5, 1.25, 2.25, 3.25, 2.0, 2.5, 3.5}));
  EXPECT_EQ(read_doubles(file, "/lines/surface/requested_points"),
            (std::vector<double>{1.0, 2.0, 3.5, 1.3, 2.2, 3.3, 2.0, 2.5, 3.5}));
  EXPECT_EQ(read_all<std::uint8_t>(file, "/lines/surface/node_kind", H5T_NATIVE_UINT8),
            (std::vector<std::uint8_t>{0, 1, 0}));
  EXPECT_EQ(read_all<std::uint32_t>(file, "/lines/surface/node_index", H5T_NATIVE_UINT32),
            (std::vector<std::uint32_t>{0, 0, 1, 0, 0, 0, 2, 1, 1}));
  EXPECT_EQ(dims_of(file, "/lines/surface/displacement"), (std::vector<hsize_t>{2, 3, 3}));
  EXPECT_EQ(read_doubles(file, "/lines/surface/displacement"), flat(l.displacement));
  EXPECT_EQ(read_doubles(file, "/lines/surface/velocity"), flat(l.velocity));
  EXPECT_EQ(units(file, "/lines/surface/node_kind"), "1");
  EXPECT_EQ(units(file, "/lines/surface/velocity"), "m/s");
  const std::vector<double> distance = read_doubles(file, "/lines/surface/distance");
  ASSERT_EQ(distance.size(), 3u);
  EXPECT_EQ(distance[0], 0.0);
  EXPECT_NEAR(distance[1], std::sqrt(0.3 * 0.3 + 0.2 * 0.2 + 0.2 * 0.2), 1e-15);
  EXPECT_NEAR(distance[2], std::sqrt(1.0 + 0.5 * 0.5), 1e-15);

  // Dimension scales: every axis of the series is a named coordinate.
  EXPECT_EQ(scale_of(file, "/probes/receiver/displacement", 0), "time");
  EXPECT_EQ(scale_of(file, "/probes/receiver/acceleration", 1), "component");
  EXPECT_EQ(scale_of(file, "/lines/surface/velocity", 0), "time");
  EXPECT_EQ(scale_of(file, "/lines/surface/velocity", 1), "distance");
  EXPECT_EQ(scale_of(file, "/lines/surface/velocity", 2), "component");
  EXPECT_EQ(scale_of(file, "/lines/surface/positions", 0), "distance");

  // Run.
  EXPECT_EQ(double_attribute(file, "/run", "dt"), 1e-5);
  EXPECT_EQ(double_attribute(file, "/run", "dt_limit"), 1.2e-5);
  EXPECT_EQ(u64_attribute(file, "/run", "steps"), 100u);
  EXPECT_EQ(double_attribute(file, "/run", "end_time"), 1e-3);
  EXPECT_EQ(double_attribute(file, "/run", "wall_seconds"), 0.25);
  EXPECT_EQ(numeric_attribute<std::int32_t>(file, "/run", "threads", H5T_NATIVE_INT32),
            std::vector<std::int32_t>{4});
  EXPECT_EQ(double_attribute(file, "/run", "bar_updates_per_second"), 3.5e8);
  EXPECT_EQ(double_attribute(file, "/run", "max_relative_residual"), 2e-7);
  EXPECT_EQ(string_attribute(file, "/run", "geometry"), "nonlinear");
}

TEST_F(ResultWriterTest, FileExistsOnlyUnderItsPartialNameUntilFinish) {
  const fs::path path = dir_ / "result.h5";
  const fs::path partial = dir_ / "result.h5.partial";
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  EXPECT_EQ(writer.value()->partial_path(), partial);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(partial));
  ASSERT_TRUE(writer.value()->write_snapshot(make_snapshot(lattice_, 0)).ok());
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(partial));
  ASSERT_TRUE(writer.value()->finish(make_info(), make_records(lattice_), {}).ok());
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(partial));
  writer.value().reset();
  EXPECT_TRUE(fs::exists(path));
}

TEST_F(ResultWriterTest, DestroyingWithoutFinishRemovesThePartialFile) {
  const fs::path path = dir_ / "result.h5";
  {
    auto writer = ResultWriter::create(path, model_, lattice_);
    ASSERT_TRUE(writer.ok()) << writer.status().to_string();
    ASSERT_TRUE(writer.value()->write_snapshot(make_snapshot(lattice_, 0)).ok());
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(dir_ / "result.h5.partial"));
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(ResultWriterTest, CreateInAMissingDirectoryFailsNamingThePath) {
  const fs::path path = dir_ / "no" / "such" / "dir" / "result.h5";
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_FALSE(writer.ok());
  EXPECT_EQ(writer.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(writer.status().message().find(path.string()), std::string::npos)
      << writer.status().message();
  EXPECT_NE(writer.status().message().find("does not exist"), std::string::npos)
      << writer.status().message();
  EXPECT_FALSE(fs::exists(dir_ / "no"));
}

TEST_F(ResultWriterTest, CreateWhereTheDirectoryIsAFileFails) {
  const fs::path not_a_dir = dir_ / "plain_file";
  std::ofstream(not_a_dir) << "x";
  const fs::path path = not_a_dir / "result.h5";
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_FALSE(writer.ok());
  EXPECT_EQ(writer.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(writer.status().message().find(path.string()), std::string::npos)
      << writer.status().message();
}

TEST_F(ResultWriterTest, CreateReportsTheHdf5AndOsReasonWhenThePartialNameIsTaken) {
  const fs::path path = dir_ / "result.h5";
  ASSERT_TRUE(fs::create_directory(dir_ / "result.h5.partial"));
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_FALSE(writer.ok());
  EXPECT_EQ(writer.status().code(), StatusCode::kUnavailable);
  EXPECT_NE(writer.status().message().find(path.string()), std::string::npos)
      << writer.status().message();
  EXPECT_NE(writer.status().message().find("Is a directory"), std::string::npos)
      << writer.status().message();
  EXPECT_FALSE(fs::exists(path));
}

TEST_F(ResultWriterTest, EmptyRecordsAndNoSnapshotsGiveZeroLengthDatasets) {
  const fs::path path = dir_ / "empty.h5";
  model_.report.warnings.clear();
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  RunRecords records;
  ProbeRecord probe;
  probe.name = "silent";
  records.probes.push_back(probe);
  LineRecord line;
  line.name = "nothing";
  line.nodes.push_back({{NodeKind::Centre, 1, 0, 0},
                        lattice_.position({NodeKind::Centre, 1, 0, 0}),
                        {1.75, 2.25, 3.25}});
  records.lines.push_back(line);
  const Status finished = writer.value()->finish(make_info(), records, {});
  ASSERT_TRUE(finished.ok()) << finished.to_string();

  Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  ASSERT_GE(file.id, 0);
  EXPECT_EQ(dims_of(file, "/model/warnings"), std::vector<hsize_t>{0});
  EXPECT_EQ(dims_of(file, "/snapshots/time"), std::vector<hsize_t>{0});
  EXPECT_EQ(dims_of(file, "/snapshots/corner_displacement"), (std::vector<hsize_t>{0, 2, 2, 3, 3}));
  EXPECT_EQ(dims_of(file, "/energy/kinetic"), std::vector<hsize_t>{0});
  EXPECT_EQ(units(file, "/energy/kinetic"), "J");
  EXPECT_EQ(dims_of(file, "/probes/silent/displacement"), (std::vector<hsize_t>{0, 3}));
  EXPECT_EQ(string_attribute(file, "/probes/silent", "node_kind"), "corner");
  EXPECT_EQ(dims_of(file, "/lines/nothing/displacement"), (std::vector<hsize_t>{0, 1, 3}));
  EXPECT_EQ(read_all<std::uint8_t>(file, "/lines/nothing/node_kind", H5T_NATIVE_UINT8),
            std::vector<std::uint8_t>{1});
}

TEST_F(ResultWriterTest, FinishReplacesAnExistingFile) {
  const fs::path path = dir_ / "result.h5";
  std::ofstream(path) << "stale";
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  ASSERT_TRUE(writer.value()->finish(make_info(), make_records(lattice_), {}).ok());
  EXPECT_GT(H5Fis_hdf5(path.c_str()), 0);
}

TEST_F(ResultWriterTest, SnapshotOfTheWrongSizeIsRejectedAndNothingIsAppended) {
  const fs::path path = dir_ / "result.h5";
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  Snapshot bad = make_snapshot(lattice_, 0);
  bad.centre_velocity.pop_back();
  const Status status = writer.value()->write_snapshot(bad);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("centre_velocity"), std::string::npos) << status.message();
  EXPECT_EQ(writer.value()->snapshot_count(), 0u);
  ASSERT_TRUE(writer.value()->write_snapshot(make_snapshot(lattice_, 1)).ok());
  ASSERT_TRUE(writer.value()->finish(make_info(), RunRecords{}, {}).ok());
  Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  EXPECT_EQ(dims_of(file, "/snapshots/time"), std::vector<hsize_t>{1});
}

TEST_F(ResultWriterTest, RecordsOfInconsistentShapeOrDuplicateNamesAreRejected) {
  const fs::path path = dir_ / "result.h5";
  auto writer = ResultWriter::create(path, model_, lattice_);
  ASSERT_TRUE(writer.ok()) << writer.status().to_string();
  RunRecords records = make_records(lattice_);
  records.probes.push_back(records.probes[0]);
  EXPECT_EQ(writer.value()->finish(make_info(), records, {}).code(), StatusCode::kInvalidArgument);
  records = make_records(lattice_);
  records.lines[0].velocity.pop_back();
  EXPECT_EQ(writer.value()->finish(make_info(), records, {}).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(path));
  // The writer is still usable after a rejected call.
  ASSERT_TRUE(writer.value()->finish(make_info(), make_records(lattice_), {}).ok());
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(writer.value()->finish(make_info(), make_records(lattice_), {}).code(),
            StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace ldem
