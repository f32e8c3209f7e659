// SPDX-License-Identifier: Apache-2.0
// io/hdf5_access, the one HDF5 layer: what it writes reads back equal through
// the HDF5 C API (storage included), and failures come back as Status that
// name the object and carry HDF5's reason.
#include "io/hdf5_access.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ldem::hdf5 {
namespace {

namespace fs = std::filesystem;

/// A fresh HDF5 file in a directory removed afterwards.
class Hdf5File : public ::testing::Test {
 protected:
  void SetUp() override {
    (void)H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    dir_ = fs::temp_directory_path() / ("ldem_hdf5_access_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    file_ = H5Fcreate((dir_ / "f.h5").c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(file_, 0);
  }
  void TearDown() override {
    if (file_ >= 0) H5Fclose(file_);
    fs::remove_all(dir_);
  }
  /// The layout of a dataset (H5D_CONTIGUOUS or H5D_CHUNKED) and its chunk.
  H5D_layout_t layout(const char* path, std::vector<hsize_t>* chunk = nullptr) const {
    Handle dataset(H5Dopen2(file_, path, H5P_DEFAULT), H5Dclose);
    Handle dcpl(H5Dget_create_plist(dataset.get()), H5Pclose);
    const H5D_layout_t kind = H5Pget_layout(dcpl.get());
    if (chunk != nullptr && kind == H5D_CHUNKED) {
      chunk->assign(static_cast<std::size_t>(H5Pget_chunk(dcpl.get(), 0, nullptr)), 0);
      H5Pget_chunk(dcpl.get(), int(chunk->size()), chunk->data());
    }
    return kind;
  }
  fs::path dir_;
  hid_t file_ = -1;
};

TEST_F(Hdf5File, DatasetsReadBackWithTheirShapeUnitsAndStorage) {
  const std::vector<std::uint32_t> indices{1, 2, 3, 4, 5, 6};
  ASSERT_TRUE(write_dataset(file_, "indices", indices.data(), {2, 3}, {}, false, "1").ok());
  const std::vector<double> series{0.5, -1.25, 3e-9, 4, 5, 6, 7, 8};
  ASSERT_TRUE(write_dataset(file_, "series", series.data(), {4, 2}, {2, 2}, true, "m").ok());

  std::vector<hsize_t> dims;
  Result<std::vector<double>> back = read_doubles(file_, "indices", &dims);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back.value(), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(dims, (std::vector<hsize_t>{2, 3}));
  back = read_doubles(file_, "series", &dims);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back.value(), series);
  EXPECT_EQ(dims, (std::vector<hsize_t>{4, 2}));

  EXPECT_EQ(layout("indices"), H5D_CONTIGUOUS);
  std::vector<hsize_t> chunk;
  EXPECT_EQ(layout("series", &chunk), H5D_CHUNKED);
  EXPECT_EQ(chunk, (std::vector<hsize_t>{2, 2}));
  Handle dataset(H5Dopen2(file_, "series", H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  hsize_t current[2], maximum[2];
  H5Sget_simple_extent_dims(space.get(), current, maximum);
  EXPECT_EQ(maximum[0], H5S_UNLIMITED);  // extendible
  EXPECT_EQ(maximum[1], 2u);
  Result<std::string> units = read_string_attribute(dataset.get(), "units");
  ASSERT_TRUE(units.ok()) << units.status().to_string();
  EXPECT_EQ(units.value(), "m");
}

TEST_F(Hdf5File, ManyDoublesAreChunkedInWholeRows) {
  // 3000 rows of 3: above the 4096-value threshold; 65536 / 3 rows a chunk.
  std::vector<double> values(9000);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = double(i) * 0.25;
  ASSERT_TRUE(write_doubles(file_, "big", values, {3000, 3}, "s").ok());
  std::vector<hsize_t> chunk;
  EXPECT_EQ(layout("big", &chunk), H5D_CHUNKED);
  EXPECT_EQ(chunk, (std::vector<hsize_t>{3000, 3}));  // 21845 rows, clamped to the 3000 there are
  ASSERT_TRUE(write_doubles(file_, "small", {1, 2, 3}, {3}, "s").ok());
  EXPECT_EQ(layout("small"), H5D_CONTIGUOUS);
  Result<std::vector<double>> back = read_doubles(file_, "big");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value(), values);

  const Status wrong = write_doubles(file_, "wrong", {1, 2, 3}, {2, 2}, "s");
  EXPECT_EQ(wrong.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(wrong.message().find("dataset wrong: 3 values for 4"), std::string::npos)
      << wrong.message();
}

TEST_F(Hdf5File, RowsAppendAndReadBackOneAtATime) {
  Result<Handle> created =
      create_dataset(file_, "rows", Types<double>::file(), {0, 2}, {1, 2}, true, "m/s");
  ASSERT_TRUE(created.ok()) << created.status().to_string();
  ASSERT_EQ(created->close(), 0);
  for (hsize_t row = 0; row < 3; ++row) {
    const double values[2] = {double(row), -double(row) / 8};
    ASSERT_TRUE(append_row(file_, "rows", H5T_NATIVE_DOUBLE, values, row, {2}).ok());
  }
  double middle[2] = {0, 0};
  ASSERT_TRUE(read_row(file_, "rows", H5T_NATIVE_DOUBLE, middle, 1, {2}).ok());
  EXPECT_EQ(middle[0], 1.0);
  EXPECT_EQ(middle[1], -0.125);
  std::vector<hsize_t> dims;
  Result<std::vector<double>> all = read_doubles(file_, "rows", &dims);
  ASSERT_TRUE(all.ok());
  EXPECT_EQ(dims, (std::vector<hsize_t>{3, 2}));
  EXPECT_EQ(all.value(), (std::vector<double>{0, -0.0, 1, -0.125, 2, -0.25}));
  const Status past_the_end = read_row(file_, "rows", H5T_NATIVE_DOUBLE, middle, 3, {2});
  EXPECT_FALSE(past_the_end.ok());
  EXPECT_NE(past_the_end.message().find("rows"), std::string::npos) << past_the_end.message();
}

TEST_F(Hdf5File, StringsAndAttributesReadBack) {
  ASSERT_TRUE(write_strings(file_, "names", {"soil", "", "béton"}).ok());
  ASSERT_TRUE(write_strings(file_, "text", {"name: \"x\"\n"}, true).ok());
  Result<std::vector<std::string>> names = read_strings(file_, "names");
  ASSERT_TRUE(names.ok()) << names.status().to_string();
  EXPECT_EQ(names.value(), (std::vector<std::string>{"soil", "", "béton"}));
  Result<std::vector<std::string>> text = read_strings(file_, "text");
  ASSERT_TRUE(text.ok()) << text.status().to_string();
  EXPECT_EQ(text.value(), (std::vector<std::string>{"name: \"x\"\n"}));

  ASSERT_TRUE(write_attribute(file_, "speed", 1500.5).ok());
  ASSERT_TRUE(write_attribute(file_, "origin", std::vector<double>{1, 2, 3}).ok());
  ASSERT_TRUE(write_scalar_attribute(file_, "steps", std::uint64_t{1} << 40).ok());
  ASSERT_TRUE(write_attribute(file_, "kind", std::string("corner")).ok());
  EXPECT_EQ(read_number_attribute(file_, "speed").value(), 1500.5);
  EXPECT_EQ(read_number_attribute(file_, "steps").value(), double(std::uint64_t{1} << 40));
  EXPECT_EQ(read_numbers_attribute(file_, "origin").value(), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(read_string_attribute(file_, "kind").value(), "corner");

  const Result<double> three = read_number_attribute(file_, "origin");
  EXPECT_EQ(three.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(three.status().message().find("attribute origin has 3 values, expected one"),
            std::string::npos)
      << three.status().message();
  EXPECT_EQ(read_number_attribute(file_, "missing").status().code(), StatusCode::kNotFound);
}

TEST_F(Hdf5File, GroupsAndPathsAreFoundOrNamed) {
  Result<Handle> a = create_group(file_, "a");
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(create_group(a->get(), "b").ok());
  ASSERT_TRUE(create_group(a->get(), "c").ok());
  EXPECT_TRUE(exists(file_, "a/b"));
  EXPECT_TRUE(exists(a->get(), "/a/c"));  // from the root, whatever the parent
  EXPECT_FALSE(exists(a->get(), "/b"));
  EXPECT_TRUE(open_group(file_, "/a").ok());
  EXPECT_FALSE(exists(file_, "a/x/y"));  // a missing middle component is not an error
  EXPECT_FALSE(exists(file_, "z"));
  EXPECT_EQ(members(a->get()), (std::vector<std::string>{"b", "c"}));

  const Result<Handle> missing = open_group(file_, "a/x");
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(missing.status().message(), "no group a/x");
  EXPECT_EQ(read_doubles(file_, "a/b/d").status().code(), StatusCode::kNotFound);

  // HDF5's own reason comes through, and the stack is left clear.
  const Result<Handle> twice = create_group(file_, "a");
  EXPECT_EQ(twice.status().code(), StatusCode::kUnavailable);
  EXPECT_EQ(twice.status().message().rfind("cannot create group a: ", 0), 0u)
      << twice.status().message();
  EXPECT_EQ(twice.status().message().find("unknown HDF5 error"), std::string::npos)
      << twice.status().message();
  EXPECT_EQ(H5Eget_num(H5E_DEFAULT), 0);
}

class ResultFile : public Hdf5File {
 protected:
  fs::path with_version(const std::string& name, std::uint32_t version) {
    const fs::path path = dir_ / name;
    Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    EXPECT_TRUE(write_scalar_attribute(file.get(), "format_version", version).ok());
    return path;
  }
};

TEST_F(ResultFile, OnlyVersionOneResultFilesOpen) {
  EXPECT_TRUE(open_result_read_only(with_version("v1.h5", 1)).ok());

  const Result<Handle> v2 = open_result_read_only(with_version("v2.h5", 2));
  EXPECT_EQ(v2.status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(v2.status().message(), "format_version 2, but this reader knows only 1");

  EXPECT_EQ(open_result_read_only(dir_ / "nowhere.h5").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(open_result_read_only(dir_).status().code(), StatusCode::kDataLoss);

  std::ofstream(dir_ / "text.h5") << "not HDF5";
  const Result<Handle> text = open_result_read_only(dir_ / "text.h5");
  EXPECT_EQ(text.status().code(), StatusCode::kDataLoss);
  EXPECT_EQ(text.status().message().rfind("cannot open as HDF5: ", 0), 0u)
      << text.status().message();

  // f.h5 is HDF5 but has no format_version.
  H5Fclose(file_);
  file_ = -1;
  const Result<Handle> bare = open_result_read_only(dir_ / "f.h5");
  EXPECT_EQ(bare.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(bare.status().message().find("not an ldem result file"), std::string::npos);
}

// The sec2 driver's description of a full disk, as HDF5 1.10 writes it (its
// ctime() timestamp ends in a newline): one line with what failed, the
// system's reason and the file, and no buffer address.
TEST(Hdf5Error, AFailedSystemCallReadsAsOneLineWithTheSystemsReason) {
  const std::string driver =
      "file write failed: time = Thu Dec 17 22:10:01 2026\n, filename = '/data/results/j.h5', "
      "file descriptor = 5, errno = 28, error message = 'No space left on device', buf = "
      "0x55d0c1e2a010, total write size = 1048576, bytes this sub-write = 1048576, bytes "
      "actually written = 18446744073709551615, offset = 0";
  EXPECT_EQ(readable_error(driver),
            "file write failed: No space left on device (/data/results/j.h5)");
  EXPECT_EQ(readable_error("unable to open file\nsecond line"), "unable to open file second line");
}

}  // namespace
}  // namespace ldem::hdf5
