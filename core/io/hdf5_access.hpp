// SPDX-License-Identifier: Apache-2.0
// Small HDF5 reads and writes with errors as Status, for the derived products
// (/derived), the XDMF sidecar and `ldemctl info`. Every message names the
// object; callers prefix the file. HDF5's automatic error printing must be off
// on the calling thread (open_read_only turns it off).
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

#include "common/status.hpp"
#include "io/hdf5_handle.hpp"

namespace ldem::hdf5 {

/// The innermost message of this thread's HDF5 error stack; clears the stack.
std::string error_reason();

/// Opens an ldem result file read-only: kNotFound when it does not exist,
/// kDataLoss when it is not HDF5 or not of format version 1.
Result<Handle> open_result_read_only(const std::filesystem::path& file);

/// True when every component of `path` (relative to `parent`) exists.
bool exists(hid_t parent, const std::string& path);
/// The names of a group's members, in name order.
std::vector<std::string> members(hid_t group);

Result<Handle> create_group(hid_t parent, const std::string& name);
/// kNotFound when missing.
Result<Handle> open_group(hid_t parent, const std::string& path);

/// A float64 dataset of shape `dims` (row-major) with its `units` attribute;
/// chunked and compressed when it holds many values.
Status write_doubles(hid_t parent, const std::string& name, const std::vector<double>& values,
                     const std::vector<hsize_t>& dims, const char* units);
/// A 1-D dataset of variable-length UTF-8 strings, units "1".
Status write_strings(hid_t parent, const std::string& name, const std::vector<std::string>& values);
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
