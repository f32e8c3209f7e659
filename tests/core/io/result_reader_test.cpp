// SPDX-License-Identifier: Apache-2.0
// io/result_reader on files made here with the HDF5 C API in the layout of
// docs/results.md: a line reads back as the LineRecord the recorder wrote,
// /model attributes as numbers, and every problem names the file and object.
#include "io/result_reader.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ldem {
namespace {

namespace fs = std::filesystem;

void write_doubles(hid_t parent, const char* name, const std::vector<double>& values,
                   const std::vector<hsize_t>& dims) {
  const hid_t space = H5Screate_simple(int(dims.size()), dims.data(), nullptr);
  const hid_t dataset =
      H5Dcreate2(parent, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(dataset, 0) << name;
  if (!values.empty()) {
    ASSERT_GE(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
              0);
  }
  H5Dclose(dataset);
  H5Sclose(space);
}

template <typename T>
void write_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                     const std::vector<T>& values) {
  const hsize_t n = values.size();
  const hid_t space = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  const hid_t attribute = H5Acreate2(object, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attribute, 0) << name;
  ASSERT_GE(H5Awrite(attribute, memory_type, values.data()), 0);
  H5Aclose(attribute);
  H5Sclose(space);
}

class ResultReader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ldem_result_reader_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A result file with /model and one line "surface" of 3 points and 2
  /// samples; `displacement_points` other than 3 makes that dataset wrong.
  fs::path make_file(const std::string& name, bool with_lines = true,
                     hsize_t displacement_points = 3) {
    const fs::path path = dir_ / name;
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(file, 0);
    write_attribute<std::uint32_t>(file, "format_version", H5T_STD_U32LE, H5T_NATIVE_UINT32, {1});
    const hid_t model = H5Gcreate2(file, "model", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    write_attribute<double>(model, "lambda_min", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {5.05});
    write_attribute<std::uint64_t>(model, "steps", H5T_STD_U64LE, H5T_NATIVE_UINT64, {1234});
    write_attribute<double>(model, "pair", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {1, 2});
    H5Gclose(model);
    if (with_lines) {
      const hid_t lines = H5Gcreate2(file, "lines", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      H5Gclose(H5Gcreate2(lines, "deep", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      const hid_t line = H5Gcreate2(lines, "surface", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      write_doubles(line, "time", {0.0, 0.001}, {2});
      write_doubles(line, "positions", {0, 0, 3, 0.5, 0, 3, 1, 0, 3}, {3, 3});
      write_doubles(line, "requested_points", {0.1, 0, 3, 0.6, 0, 3, 1.1, 0, 3}, {3, 3});
      std::vector<double> displacement;
      for (hsize_t i = 0; i < 2 * displacement_points * 3; ++i) displacement.push_back(1e-6 * i);
      write_doubles(line, "displacement", displacement, {2, displacement_points, 3});
      for (double& v : displacement) v *= -1e3;
      write_doubles(line, "velocity", displacement, {2, displacement_points, 3});
      H5Gclose(line);
      H5Gclose(lines);
      // Probe A as the recorder writes it; "old" as files before acceleration was recorded.
      const hid_t probes = H5Gcreate2(file, "probes", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      for (const char* name : {"A", "old"}) {
        const hid_t probe = H5Gcreate2(probes, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        write_attribute<double>(probe, "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                                {4.75, 0.25, 2.75});
        write_doubles(probe, "time", {0.0, 0.001}, {2});
        write_doubles(probe, "displacement", {1, 2, 3, 4, 5, 6}, {2, 3});
        write_doubles(probe, "velocity", {-1, -2, -3, -4, -5, -6}, {2, 3});
        if (std::string(name) == "A")
          write_doubles(probe, "acceleration", {7, 8, 9, 10, 11, 12}, {2, 3});
        H5Gclose(probe);
      }
      H5Gclose(probes);
    }
    H5Fclose(file);
    return path;
  }
  fs::path dir_;
};

TEST_F(ResultReader, ALineReadsBackAsItsRecord) {
  const Result<LineRecord> line = read_line(make_file("a.h5"), "surface");
  ASSERT_TRUE(line.ok()) << line.status().to_string();
  EXPECT_EQ(line->name, "surface");
  EXPECT_EQ(line->time, (std::vector<double>{0.0, 0.001}));
  ASSERT_EQ(line->point_count(), 3u);
  EXPECT_EQ(line->sample_count(), 2u);
  EXPECT_EQ(line->nodes[1].position.x, 0.5);
  EXPECT_EQ(line->nodes[1].position.z, 3.0);
  EXPECT_EQ(line->nodes[2].requested.x, 1.1);
  ASSERT_EQ(line->displacement.size(), 6u);
  // Sample 1, point 2: row 1 * 3 + 2 = 5, values 15..17 micrometres.
  EXPECT_EQ(line->displacement[5][0], 1e-6 * 15);
  EXPECT_EQ(line->displacement[5][2], 1e-6 * 17);
  ASSERT_EQ(line->velocity.size(), 6u);
  EXPECT_EQ(line->velocity[5][2], -1e-3 * 17);
}

TEST_F(ResultReader, AProbeReadsBackWholeAndAnOlderOneWithoutAcceleration) {
  const fs::path file = make_file("a.h5");
  const Result<ProbeRecord> a = read_probe(file, "A");
  ASSERT_TRUE(a.ok()) << a.status().to_string();
  EXPECT_EQ(a->node.position.x, 4.75);
  EXPECT_EQ(a->time, (std::vector<double>{0.0, 0.001}));
  ASSERT_EQ(a->displacement.size(), 2u);
  EXPECT_EQ(a->displacement[1][2], 6);
  EXPECT_EQ(a->velocity[1][0], -4);
  ASSERT_EQ(a->acceleration.size(), 2u);
  EXPECT_EQ(a->acceleration[0][1], 8);
  const Result<ProbeRecord> old = read_probe(file, "old");
  ASSERT_TRUE(old.ok()) << old.status().to_string();
  EXPECT_TRUE(old->acceleration.empty());
  const Result<ProbeRecord> missing = read_probe(file, "B");
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("has no probe B (/probes/B); its probes: A, old"),
            std::string::npos)
      << missing.status().message();
  const Result<std::vector<std::string>> names = record_names(file, "probes");
  ASSERT_TRUE(names.ok());
  EXPECT_EQ(names.value(), (std::vector<std::string>{"A", "old"}));
  const Result<std::vector<std::string>> none = record_names(make_file("b.h5", false), "probes");
  ASSERT_TRUE(none.ok());
  EXPECT_TRUE(none->empty());
}

TEST_F(ResultReader, AMissingLineListsTheLinesThereAre) {
  const fs::path file = make_file("a.h5");
  const Result<LineRecord> line = read_line(file, "nowhere");
  EXPECT_EQ(line.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(line.status().message(), "result file " + file.string() +
                                         ": has no line nowhere (/lines/nowhere); its lines: "
                                         "deep, surface");
  const Result<LineRecord> none = read_line(make_file("b.h5", false), "surface");
  EXPECT_EQ(none.status().code(), StatusCode::kNotFound);
  EXPECT_NE(none.status().message().find("has no /lines group"), std::string::npos);
}

TEST_F(ResultReader, AWronglyShapedOrMissingDatasetIsDataLoss) {
  const Result<LineRecord> wrong = read_line(make_file("a.h5", true, 4), "surface");
  EXPECT_EQ(wrong.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(wrong.status().message().find(
                "dataset /lines/surface/displacement has shape (2, 4, 3), expected (2, 3, 3)"),
            std::string::npos)
      << wrong.status().message();
  // The group "deep" has no datasets.
  const Result<LineRecord> empty = read_line(make_file("b.h5"), "deep");
  EXPECT_EQ(empty.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(empty.status().message().find("dataset /lines/deep/time is missing"), std::string::npos)
      << empty.status().message();
}

TEST_F(ResultReader, BadNamesAndFilesAreRefused) {
  EXPECT_EQ(read_line(make_file("a.h5"), "a/b").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(read_line(make_file("a.h5"), "").status().code(), StatusCode::kInvalidArgument);
  const Result<LineRecord> missing = read_line(dir_ / "none.h5", "surface");
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("none.h5: does not exist"), std::string::npos);
}

TEST_F(ResultReader, ModelAttributesAreNumbers) {
  const fs::path file = make_file("a.h5");
  EXPECT_EQ(read_model_attribute(file, "lambda_min").value(), 5.05);
  EXPECT_EQ(read_model_attribute(file, "steps").value(), 1234.0);
  const Result<double> missing = read_model_attribute(file, "dt");
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("attribute /model dt does not exist"),
            std::string::npos)
      << missing.status().message();
  const Result<double> pair = read_model_attribute(file, "pair");
  EXPECT_EQ(pair.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(pair.status().message().find("is not a single number"), std::string::npos)
      << pair.status().message();
}

}  // namespace
}  // namespace ldem
