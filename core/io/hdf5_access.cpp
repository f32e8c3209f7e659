// SPDX-License-Identifier: Apache-2.0
#include "io/hdf5_access.hpp"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <system_error>

namespace ldem::hdf5 {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kKnownFormatVersion = 1;
// Datasets with more values than this are chunked and compressed.
constexpr hsize_t kCompressAbove = 4096;
constexpr unsigned kDeflateLevel = 4;

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* error, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (out->empty() && error->desc != nullptr && error->desc[0] != '\0') {
    *out = error->desc;
  }
  return 0;
}

Status write_error(const std::string& what) {
  return Status(StatusCode::kUnavailable, what + ": " + error_reason());
}

Status read_error(const std::string& what) {
  return Status(StatusCode::kDataLoss, what + ": " + error_reason());
}

Result<Handle> string_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!type.valid() || H5Tset_size(type.get(), H5T_VARIABLE) < 0 ||
      H5Tset_cset(type.get(), H5T_CSET_UTF8) < 0) {
    return write_error("cannot make the string type");
  }
  return type;
}

Result<Handle> simple_space(const std::vector<hsize_t>& dims) {
  Handle space(dims.empty() ? H5Screate(H5S_SCALAR)
                            : H5Screate_simple(int(dims.size()), dims.data(), nullptr),
               H5Sclose);
  if (!space.valid()) {
    return write_error("cannot make a dataspace");
  }
  return space;
}

Status attach_units(hid_t dataset, const char* units) {
  return write_attribute(dataset, "units", std::string(units));
}

Status write_raw_attribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                           const void* values, const std::vector<hsize_t>& dims) {
  Result<Handle> space = simple_space(dims);
  if (!space.ok()) {
    return space.status();
  }
  Handle attribute(H5Acreate2(object, name, file_type, space->get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  if (!attribute.valid() || H5Awrite(attribute.get(), memory_type, values) < 0 ||
      attribute.close() < 0) {
    return write_error(std::string("cannot write attribute ") + name);
  }
  return {};
}

Result<Handle> open_attribute(hid_t object, const char* name) {
  const htri_t found = H5Aexists(object, name);
  if (found == 0) {
    return Status(StatusCode::kNotFound, std::string("no attribute ") + name);
  }
  Handle attribute(found > 0 ? H5Aopen(object, name, H5P_DEFAULT) : hid_t{-1}, H5Aclose);
  if (!attribute.valid()) {
    return read_error(std::string("cannot open attribute ") + name);
  }
  return attribute;
}

Result<Handle> open_dataset(hid_t parent, const std::string& path) {
  if (!exists(parent, path)) {
    return Status(StatusCode::kNotFound, "no dataset " + path);
  }
  Handle dataset(H5Dopen2(parent, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) {
    return read_error("cannot open dataset " + path);
  }
  return dataset;
}

herr_t collect_member(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

std::string error_reason() {
  std::string message;
  (void)H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &message);
  (void)H5Eclear2(H5E_DEFAULT);
  return message.empty() ? std::string("unknown HDF5 error") : message;
}

Result<Handle> open_result_read_only(const fs::path& file) {
  (void)H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    return Status(StatusCode::kNotFound, "does not exist");
  }
  if (fs::is_directory(file, ec)) {
    return Status(StatusCode::kDataLoss, "is a directory, not a result file");
  }
  Handle handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!handle.valid()) {
    return read_error("cannot open as HDF5");
  }
  Result<double> version = read_number_attribute(handle.get(), "format_version");
  if (!version.ok()) {
    return Status(StatusCode::kDataLoss,
                  "no readable root attribute format_version: not an ldem result file");
  }
  if (version.value() != kKnownFormatVersion) {
    std::ostringstream text;
    text << "format_version " << version.value() << ", but this reader knows only "
         << kKnownFormatVersion;
    return Status(StatusCode::kDataLoss, text.str());
  }
  return handle;
}

bool exists(hid_t parent, const std::string& path) {
  std::string prefix;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = std::min(path.find('/', start), path.size());
    if (!prefix.empty()) {
      prefix += '/';
    }
    prefix.append(path, start, slash - start);
    if (H5Lexists(parent, prefix.c_str(), H5P_DEFAULT) <= 0) {
      (void)H5Eclear2(H5E_DEFAULT);
      return false;
    }
    start = slash + 1;
  }
  return true;
}

std::vector<std::string> members(hid_t group) {
  std::vector<std::string> names;
  hsize_t index = 0;
  (void)H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect_member, &names);
  return names;
}

Result<Handle> create_group(hid_t parent, const std::string& name) {
  Handle group(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!group.valid()) {
    return write_error("cannot create group " + name);
  }
  return group;
}

Result<Handle> open_group(hid_t parent, const std::string& path) {
  if (!exists(parent, path)) {
    return Status(StatusCode::kNotFound, "no group " + path);
  }
  Handle group(H5Gopen2(parent, path.c_str(), H5P_DEFAULT), H5Gclose);
  if (!group.valid()) {
    return read_error("cannot open group " + path);
  }
  return group;
}

Status write_doubles(hid_t parent, const std::string& name, const std::vector<double>& values,
                     const std::vector<hsize_t>& dims, const char* units) {
  hsize_t count = 1;
  for (hsize_t d : dims) {
    count *= d;
  }
  if (count != values.size()) {
    return Status(StatusCode::kInvalidArgument, "dataset " + name + ": " +
                                                    std::to_string(values.size()) + " values for " +
                                                    std::to_string(count));
  }
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!dcpl.valid()) {
    return write_error("cannot make the creation properties of " + name);
  }
  if (count > kCompressAbove && !dims.empty()) {
    // Whole rows of the first dimension, about 64 Ki values a chunk.
    std::vector<hsize_t> chunk = dims;
    const hsize_t row = count / dims[0];
    chunk[0] = std::clamp<hsize_t>((hsize_t{1} << 16) / std::max<hsize_t>(row, 1), 1, dims[0]);
    if (H5Pset_chunk(dcpl.get(), int(chunk.size()), chunk.data()) < 0 ||
        H5Pset_shuffle(dcpl.get()) < 0 || H5Pset_deflate(dcpl.get(), kDeflateLevel) < 0) {
      return write_error("cannot set the chunking of " + name);
    }
  }
  Result<Handle> space = simple_space(dims);
  if (!space.ok()) {
    return space.status();
  }
  Handle dataset(H5Dcreate2(parent, name.c_str(), H5T_IEEE_F64LE, space->get(), H5P_DEFAULT,
                            dcpl.get(), H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) {
    return write_error("cannot create dataset " + name);
  }
  if (count > 0 && H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                            values.data()) < 0) {
    return write_error("cannot write dataset " + name);
  }
  if (Status s = attach_units(dataset.get(), units); !s.ok()) {
    return s;
  }
  if (dataset.close() < 0) {
    return write_error("cannot close dataset " + name);
  }
  return {};
}

Status write_strings(hid_t parent, const std::string& name,
                     const std::vector<std::string>& values) {
  Result<Handle> type = string_type();
  if (!type.ok()) {
    return type.status();
  }
  Result<Handle> space = simple_space({values.size()});
  if (!space.ok()) {
    return space.status();
  }
  Handle dataset(H5Dcreate2(parent, name.c_str(), type->get(), space->get(), H5P_DEFAULT,
                            H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose);
  if (!dataset.valid()) {
    return write_error("cannot create dataset " + name);
  }
  std::vector<const char*> pointers;
  for (const std::string& v : values) {
    pointers.push_back(v.c_str());
  }
  if (!pointers.empty() &&
      H5Dwrite(dataset.get(), type->get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()) < 0) {
    return write_error("cannot write dataset " + name);
  }
  if (Status s = attach_units(dataset.get(), "1"); !s.ok()) {
    return s;
  }
  if (dataset.close() < 0) {
    return write_error("cannot close dataset " + name);
  }
  return {};
}

Status write_attribute(hid_t object, const char* name, double value) {
  return write_raw_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, {});
}

Status write_attribute(hid_t object, const char* name, const std::vector<double>& values) {
  return write_raw_attribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, values.data(),
                             {values.size()});
}

Status write_attribute(hid_t object, const char* name, const std::string& value) {
  Result<Handle> type = string_type();
  if (!type.ok()) {
    return type.status();
  }
  const char* text = value.c_str();
  return write_raw_attribute(object, name, type->get(), type->get(), &text, {});
}

Result<std::vector<double>> read_doubles(hid_t parent, const std::string& path,
                                         std::vector<hsize_t>* dims) {
  Result<Handle> dataset = open_dataset(parent, path);
  if (!dataset.ok()) {
    return dataset.status();
  }
  Handle space(H5Dget_space(dataset->get()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) {
    return read_error("cannot read the shape of " + path);
  }
  std::vector<hsize_t> shape(static_cast<std::size_t>(rank));
  (void)H5Sget_simple_extent_dims(space.get(), shape.data(), nullptr);
  hsize_t count = 1;
  for (hsize_t d : shape) {
    count *= d;
  }
  std::vector<double> values(count);
  if (count > 0 && H5Dread(dataset->get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           values.data()) < 0) {
    return read_error("cannot read dataset " + path + " as numbers");
  }
  if (dims != nullptr) {
    *dims = shape;
  }
  return values;
}

Result<std::vector<std::string>> read_strings(hid_t parent, const std::string& path) {
  Result<Handle> dataset = open_dataset(parent, path);
  if (!dataset.ok()) {
    return dataset.status();
  }
  Handle space(H5Dget_space(dataset->get()), H5Sclose);
  const hssize_t count = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  Result<Handle> type = string_type();
  if (count < 0 || !type.ok()) {
    return read_error("cannot read the shape of " + path);
  }
  std::vector<char*> pointers(static_cast<std::size_t>(count), nullptr);
  if (count > 0 &&
      H5Dread(dataset->get(), type->get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()) < 0) {
    return read_error("cannot read dataset " + path + " as strings");
  }
  std::vector<std::string> values;
  for (char* p : pointers) {
    values.emplace_back(p != nullptr ? p : "");
  }
  if (count > 0) {
    (void)H5Dvlen_reclaim(type->get(), space.get(), H5P_DEFAULT, pointers.data());
  }
  return values;
}

Result<std::vector<double>> read_numbers_attribute(hid_t object, const char* name) {
  Result<Handle> attribute = open_attribute(object, name);
  if (!attribute.ok()) {
    return attribute.status();
  }
  Handle space(H5Aget_space(attribute->get()), H5Sclose);
  const hssize_t count = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if (count < 0) {
    return read_error(std::string("cannot read the shape of attribute ") + name);
  }
  std::vector<double> values(static_cast<std::size_t>(count));
  if (H5Aread(attribute->get(), H5T_NATIVE_DOUBLE, values.data()) < 0) {
    return read_error(std::string("cannot read attribute ") + name + " as numbers");
  }
  return values;
}

Result<double> read_number_attribute(hid_t object, const char* name) {
  Result<std::vector<double>> values = read_numbers_attribute(object, name);
  if (!values.ok()) {
    return values.status();
  }
  if (values->size() != 1) {
    return Status(StatusCode::kDataLoss, std::string("attribute ") + name + " has " +
                                             std::to_string(values->size()) +
                                             " values, expected one");
  }
  return values->front();
}

Result<std::string> read_string_attribute(hid_t object, const char* name) {
  Result<Handle> attribute = open_attribute(object, name);
  if (!attribute.ok()) {
    return attribute.status();
  }
  Result<Handle> type = string_type();
  if (!type.ok()) {
    return type.status();
  }
  char* text = nullptr;
  if (H5Aread(attribute->get(), type->get(), &text) < 0) {
    return read_error(std::string("cannot read attribute ") + name + " as a string");
  }
  std::string value = text != nullptr ? text : "";
  H5free_memory(text);
  return value;
}

}  // namespace ldem::hdf5
