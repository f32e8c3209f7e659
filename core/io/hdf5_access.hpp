// SPDX-License-Identifier: Apache-2.0
// The one HDF5 layer of ldem: types, dataspaces, groups, attributes and
// datasets with errors as Status (STYLE 2.5), for the result writer and
// reader, the derived products (/derived), the XDMF sidecar and `ldemctl
// info`. Every message names the object; callers prefix the file. HDF5's
// automatic error printing must be off on the calling thread
// (open_result_read_only and the result writer turn it off).
#pragma once

#include <hdf5.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "io/hdf5_handle.hpp"

namespace ldem::hdf5 {

/// The innermost message of this thread's HDF5 error stack (the one that
/// names the file and the OS error where there is one); clears the stack.
/// H5E calls do not clear the stack, so this must run before any other H5 call.
std::string error_reason();
/// An HDF5 error description made one readable line: for a failed system
/// call, what failed, the system's message and the file, without the
/// driver's timestamps, descriptors and buffer addresses.
std::string readable_error(const std::string& description);
/// kUnavailable: `what` and error_reason() (for writes).
Status write_error(const std::string& what);
/// kDataLoss: `what` and error_reason() (for reads).
Status read_error(const std::string& what);

/// The file (little-endian) and memory types of each stored element type.
template <typename T>
struct Types;
template <>
struct Types<double> {
  static hid_t file() { return H5T_IEEE_F64LE; }
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
};
template <>
struct Types<std::uint64_t> {
  static hid_t file() { return H5T_STD_U64LE; }
  static hid_t memory() { return H5T_NATIVE_UINT64; }
};
template <>
struct Types<std::uint32_t> {
  static hid_t file() { return H5T_STD_U32LE; }
  static hid_t memory() { return H5T_NATIVE_UINT32; }
};
template <>
struct Types<std::int32_t> {
  static hid_t file() { return H5T_STD_I32LE; }
  static hid_t memory() { return H5T_NATIVE_INT32; }
};
template <>
struct Types<std::uint16_t> {
  static hid_t file() { return H5T_STD_U16LE; }
  static hid_t memory() { return H5T_NATIVE_UINT16; }
};
template <>
struct Types<std::uint8_t> {
  static hid_t file() { return H5T_STD_U8LE; }
  static hid_t memory() { return H5T_NATIVE_UINT8; }
};

/// Variable-length UTF-8 strings: h5py reads them as str (attributes) or with
/// .asstr() (datasets), and no length limit has to be chosen.
Result<Handle> string_type();
/// A scalar dataspace for no `dims`, else a simple one (`maxdims` may be null).
Result<Handle> make_space(const std::vector<hsize_t>& dims,
                          const std::vector<hsize_t>* maxdims = nullptr);

/// Opens an ldem result file read-only: kNotFound when it does not exist,
/// kDataLoss when it is not HDF5 or not of format version 1.
Result<Handle> open_result_read_only(const std::filesystem::path& file);

/// True when every component of `path` exists (relative to `parent`, or to
/// the file's root group when it starts with '/').
bool exists(hid_t parent, const std::string& path);
/// The names of a group's members, in name order.
std::vector<std::string> members(hid_t group);

Result<Handle> create_group(hid_t parent, const std::string& name);
/// kNotFound when missing.
Result<Handle> open_group(hid_t parent, const std::string& path);

/// Creates a dataset of `file_type` and shape `dims` with its `units`
/// attribute. A non-empty `chunk` (one entry per dimension) selects chunked
/// storage with shuffle and deflate; `extendible` then makes the first
/// dimension unlimited.
Result<Handle> create_dataset(hid_t parent, const std::string& name, hid_t file_type,
                              const std::vector<hsize_t>& dims, const std::vector<hsize_t>& chunk,
                              bool extendible, const char* units);
/// create_dataset(), then all of `values` (row-major, `count` of them) written
/// and the dataset closed.
Status write_dataset(hid_t parent, const std::string& name, hid_t file_type, hid_t memory_type,
                     const void* values, hsize_t count, const std::vector<hsize_t>& dims,
                     const std::vector<hsize_t>& chunk, bool extendible, const char* units);
template <typename T>
Status write_dataset(hid_t parent, const std::string& name, const T* values,
                     const std::vector<hsize_t>& dims, const std::vector<hsize_t>& chunk,
                     bool extendible, const char* units) {
  hsize_t count = 1;
  for (hsize_t d : dims) count *= d;
  return write_dataset(parent, name, Types<T>::file(), Types<T>::memory(), values, count, dims,
                       chunk, extendible, units);
}
/// A float64 dataset of shape `dims` (row-major) with its `units` attribute;
/// chunked (whole rows, about 64 Ki values a chunk) and compressed when it
/// holds more than 4096 values. kInvalidArgument when `values` does not fill `dims`.
Status write_doubles(hid_t parent, const std::string& name, const std::vector<double>& values,
                     const std::vector<hsize_t>& dims, const char* units);
/// A 1-D dataset of variable-length UTF-8 strings (a scalar one holding
/// values[0] if `scalar`), units "1".
Status write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& values,
                     bool scalar = false);

/// Grows the extendible dataset at `path` by one row (index `row`, of shape
/// `row_dims`) and writes `values` into it.
Status append_row(hid_t parent, const std::string& path, hid_t memory_type, const void* values,
                  hsize_t row, const std::vector<hsize_t>& row_dims);
/// Reads row `row` (of shape `row_dims`) of the dataset at `path` into `into`.
Status read_row(hid_t parent, const std::string& path, hid_t memory_type, void* into, hsize_t row,
                const std::vector<hsize_t>& row_dims);

/// An attribute of `dims` (scalar for none) from `values`.
Status write_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                       const void* values, const std::vector<hsize_t>& dims);
template <typename T>
Status write_scalar_attribute(hid_t object, const char* name, T value) {
  return write_attribute(object, name, Types<T>::file(), Types<T>::memory(), &value, {});
}
template <typename T, std::size_t N>
Status write_array_attribute(hid_t object, const char* name, const std::array<T, N>& values) {
  return write_attribute(object, name, Types<T>::file(), Types<T>::memory(), values.data(), {N});
}
Status write_attribute(hid_t object, const char* name, double value);
Status write_attribute(hid_t object, const char* name, const std::vector<double>& values);
Status write_attribute(hid_t object, const char* name, const std::string& value);

/// A numeric dataset converted to double, and its shape. kNotFound when
/// missing, kDataLoss when unreadable.
Result<std::vector<double>> read_doubles(hid_t parent, const std::string& path,
                                         std::vector<hsize_t>* dims = nullptr);
Result<std::vector<std::string>> read_strings(hid_t parent, const std::string& path);
/// A numeric attribute (any shape) converted to double; kNotFound when missing.
Result<std::vector<double>> read_numbers_attribute(hid_t object, const char* name);
Result<double> read_number_attribute(hid_t object, const char* name);
Result<std::string> read_string_attribute(hid_t object, const char* name);

}  // namespace ldem::hdf5
