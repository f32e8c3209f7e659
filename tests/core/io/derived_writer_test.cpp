// SPDX-License-Identifier: Apache-2.0
// /derived: what write_derived stores, read_derived gives back, none and NaN
// included; files without /derived are kNotFound.
#include "io/derived_writer.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>

#include "io/derived_reader.hpp"

namespace ldem {
namespace {

namespace fs = std::filesystem;

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("ldem_derived_" + std::to_string(getpid()) + "_" + name);
}

/// A result-file stand-in: an HDF5 file with the root format_version of 1.
hid_t create_file(const fs::path& path, bool with_version = true) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (with_version) {
    const std::uint32_t version = 1;
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attribute =
        H5Acreate2(file, "format_version", H5T_STD_U32LE, space, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, H5T_NATIVE_UINT32, &version);
    H5Aclose(attribute);
    H5Sclose(space);
  }
  return file;
}

DerivedProducts example() {
  DerivedProducts d;
  d.notes = {"f-k map of line short: needs at least 4 distinct points, got 2"};
  d.excitations.push_back({"source_O", "m", {0, 0.25, 0.5}, {0, 1e-3, -2e-3}});
  d.excitations.push_back({"a/b", "Pa", {0, 1}, {5, 6}});  // not a group name
  ArrivalSummary a;
  a.source = "source_O";
  a.source_point = {0.25, 0, 23.75};
  a.first_motion_phase = "P";
  a.p_wave_speed = 475.7;
  a.s_wave_speed = 274.64;
  a.rayleigh_speed = 252.51;
  a.source_first_motion = 0.0201;
  a.source_group_arrival = 0.0302;
  ProbeArrivals p;
  p.probe = "A";
  p.position = {24.75, 0, 23.75};
  p.distance = 24.5;
  p.phi_degrees = 0;
  p.first_motion = 0.0521;
  p.group_arrival = std::nullopt;  // stored as NaN
  p.theory_p = 0.0515;
  p.theory_s = 0.0892;
  p.theory_r = 0.0970;
  p.first_motion_error = 0.0117;
  a.probes.push_back(p);
  d.arrivals = a;
  DirectionAnalysis dir;
  dir.prefix = "arc";
  dir.samples.push_back({"arc_00", 0, 24, 0.05, 480, 1.01});
  dir.samples.push_back({"arc_05", 5, 24, 0.051, 470.6, 0.99});
  dir.mean_speed = 475.3;
  dir.theory_speed = 475.7;
  dir.largest_deviation = 0.01;
  d.direction = dir;
  FkMap m;
  m.line = "surface";
  m.frequency = {0, 2, 4};
  m.wavenumber = {-0.01, 0, 0.01, 0.02};
  m.amplitude = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  m.frequency_step = 2;
  m.wavenumber_step = 0.01;
  m.time_step = 6.37e-4;
  m.spacing = 0.5025;
  m.samples = 5;
  m.points = 4;
  m.theory = {475.7, 274.64, 252.51};
  m.peak = {4, 0.02, 12};
  m.line_peaks = {FkPeak{2, 0, 6}, FkPeak{4, 0.01, 11}, FkPeak{4, 0.02, 12}};
  d.fk_maps.push_back(m);
  return d;
}

TEST(DerivedWriter, WhatIsWrittenReadsBackEqual) {
  const fs::path path = temp_path("roundtrip.h5");
  const hid_t file = create_file(path);
  const DerivedProducts d = example();
  ASSERT_TRUE(write_derived(file, d).ok());
  H5Fclose(file);

  auto back = read_derived(path);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->notes, d.notes);
  ASSERT_EQ(back->excitations.size(), 2u);
  // Read in name order: "excitation_1" (the renamed "a/b") before "source_O".
  EXPECT_EQ(back->excitations[0].name, "a/b");
  EXPECT_EQ(back->excitations[0].units, "Pa");
  EXPECT_EQ(back->excitations[1].name, "source_O");
  EXPECT_EQ(back->excitations[1].time, d.excitations[0].time);
  EXPECT_EQ(back->excitations[1].value, d.excitations[0].value);

  ASSERT_TRUE(back->arrivals.has_value());
  const ArrivalSummary& a = *back->arrivals;
  EXPECT_EQ(a.source, "source_O");
  EXPECT_EQ(a.source_point.z, 23.75);
  EXPECT_EQ(a.first_motion_phase, "P");
  EXPECT_EQ(a.rayleigh_speed, 252.51);
  EXPECT_EQ(a.source_group_arrival, 0.0302);
  ASSERT_EQ(a.probes.size(), 1u);
  EXPECT_EQ(a.probes[0].probe, "A");
  EXPECT_EQ(a.probes[0].position.x, 24.75);
  EXPECT_EQ(a.probes[0].first_motion, 0.0521);
  EXPECT_FALSE(a.probes[0].group_arrival.has_value());
  EXPECT_FALSE(a.probes[0].group_arrival_error.has_value());
  EXPECT_EQ(a.probes[0].first_motion_error, 0.0117);
  EXPECT_EQ(a.probes[0].theory_r, 0.0970);

  ASSERT_TRUE(back->direction.has_value());
  ASSERT_EQ(back->direction->samples.size(), 2u);
  EXPECT_EQ(back->direction->samples[1].probe, "arc_05");
  EXPECT_EQ(back->direction->samples[1].speed, 470.6);
  EXPECT_EQ(back->direction->largest_deviation, 0.01);

  ASSERT_EQ(back->fk_maps.size(), 1u);
  const FkMap& m = back->fk_maps[0];
  EXPECT_EQ(m.line, "surface");
  EXPECT_EQ(m.amplitude, d.fk_maps[0].amplitude);
  EXPECT_EQ(m.wavenumber, d.fk_maps[0].wavenumber);
  EXPECT_EQ(m.points, 4u);
  EXPECT_EQ(m.peak.amplitude, 12);
  EXPECT_EQ(m.line_peaks[0].frequency, 2);
  EXPECT_EQ(m.line_peaks[1].wavenumber, 0.01);
  EXPECT_EQ(m.theory.s_wave_speed, 274.64);
  fs::remove(path);
}

TEST(DerivedWriter, OptionalProductsThatAreAbsentStayAbsent) {
  const fs::path path = temp_path("empty.h5");
  const hid_t file = create_file(path);
  ASSERT_TRUE(write_derived(file, DerivedProducts{}).ok());
  H5Fclose(file);
  auto back = read_derived(path);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_FALSE(back->arrivals.has_value());
  EXPECT_FALSE(back->direction.has_value());
  EXPECT_TRUE(back->fk_maps.empty());
  EXPECT_TRUE(back->excitations.empty());
  fs::remove(path);
}

TEST(DerivedReader, MissingFileOrGroupIsNotFoundAndAForeignFileIsDataLoss) {
  auto missing = read_derived(temp_path("nowhere.h5"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);

  const fs::path bare = temp_path("bare.h5");
  H5Fclose(create_file(bare));
  auto no_group = read_derived(bare);
  ASSERT_FALSE(no_group.ok());
  EXPECT_EQ(no_group.status().code(), StatusCode::kNotFound);
  EXPECT_NE(no_group.status().message().find("/derived"), std::string::npos);
  EXPECT_NE(no_group.status().message().find(bare.string()), std::string::npos);

  const fs::path foreign = temp_path("foreign.h5");
  H5Fclose(create_file(foreign, false));
  auto not_ours = read_derived(foreign);
  ASSERT_FALSE(not_ours.ok());
  EXPECT_EQ(not_ours.status().code(), StatusCode::kDataLoss);
  fs::remove(bare);
  fs::remove(foreign);
}

TEST(DerivedReader, IncompleteGroupIsDataLossNamingTheObject) {
  const fs::path path = temp_path("broken.h5");
  const hid_t file = create_file(path);
  DerivedProducts d = example();
  ASSERT_TRUE(write_derived(file, d).ok());
  H5Ldelete(file, "/derived/arrivals/theory_s", H5P_DEFAULT);
  H5Fclose(file);
  auto back = read_derived(path);
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(back.status().message().find("/derived/arrivals"), std::string::npos)
      << back.status().message();
  EXPECT_NE(back.status().message().find("theory_s"), std::string::npos);
  fs::remove(path);
}

}  // namespace
}  // namespace ldem
