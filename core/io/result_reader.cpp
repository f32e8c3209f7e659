// SPDX-License-Identifier: Apache-2.0
// Reads back parts of a result file (docs/results.md). HDF5 errors become
// Status at once (STYLE 2.5); every message names the file and the object.
#include "io/result_reader.hpp"

#include "io/hdf5_handle.hpp"

#include <hdf5.h>

#include <cstdint>
#include <system_error>
#include <utility>

namespace ldem {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kKnownFormatVersion = 1;

using hdf5::Handle;

herr_t collect_error(unsigned /*n*/, const H5E_error2_t* error, void* data) {
  auto* out = static_cast<std::string*>(data);
  if (out->empty() && error->desc != nullptr && error->desc[0] != '\0') {
    *out = error->desc;
  }
  return 0;
}

/// The innermost message of this thread's HDF5 error stack, then clears it.
std::string hdf5_reason() {
  std::string message;
  (void)H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_error, &message);
  (void)H5Eclear2(H5E_DEFAULT);
  return message.empty() ? std::string("unknown HDF5 error") : message;
}

Status error(StatusCode code, const fs::path& file, const std::string& what) {
  return Status(code, "result file " + file.string() + ": " + what);
}

/// Opens the file read-only, after checking it exists and is a format it knows.
Result<Handle> open_result(const fs::path& file) {
  (void)H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    return error(StatusCode::kNotFound, file, "does not exist");
  }
  if (fs::is_directory(file, ec)) {
    return error(StatusCode::kDataLoss, file, "is a directory, not a result file");
  }
  Handle handle(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!handle.valid()) {
    return error(StatusCode::kDataLoss, file, "cannot open as HDF5: " + hdf5_reason());
  }
  const htri_t has_version = H5Aexists(handle.get(), "format_version");
  if (has_version <= 0) {
    (void)H5Eclear2(H5E_DEFAULT);
    return error(StatusCode::kDataLoss, file,
                 "no root attribute format_version: not an ldem result file");
  }
  Handle attribute(H5Aopen(handle.get(), "format_version", H5P_DEFAULT), H5Aclose);
  std::uint32_t version = 0;
  if (!attribute.valid() || H5Aread(attribute.get(), H5T_NATIVE_UINT32, &version) < 0) {
    return error(StatusCode::kDataLoss, file,
                 "cannot read root attribute format_version: " + hdf5_reason());
  }
  if (version != kKnownFormatVersion) {
    return error(StatusCode::kDataLoss, file,
                 "format_version " + std::to_string(version) + ", but this reader knows only " +
                     std::to_string(kKnownFormatVersion));
  }
  return handle;
}

herr_t collect_name(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/, void* data) {
  auto* out = static_cast<std::string*>(data);
  *out += (out->empty() ? "" : ", ") + std::string(name);
  return 0;
}

/// The names of the links in `group`, comma separated ("" if none).
std::string member_names(hid_t group) {
  std::string names;
  hsize_t index = 0;
  if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names) < 0) {
    (void)H5Eclear2(H5E_DEFAULT);
  }
  return names;
}

/// Reads the float64 dataset `path` whole, checking its shape: a dimension of
/// -1 in `expected` takes what the file has and is reported in `dims`.
Status read_doubles(hid_t file_id, const fs::path& file, const std::string& path,
                    std::vector<hsize_t> expected, std::vector<hsize_t>& dims,
                    std::vector<double>& values) {
  const htri_t exists = H5Lexists(file_id, path.c_str(), H5P_DEFAULT);
  if (exists <= 0) {
    (void)H5Eclear2(H5E_DEFAULT);
    return error(StatusCode::kDataLoss, file, "dataset " + path + " is missing");
  }
  Handle dataset(H5Dopen2(file_id, path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) {
    return error(StatusCode::kDataLoss, file, "cannot open dataset " + path + ": " + hdf5_reason());
  }
  Handle type(H5Dget_type(dataset.get()), H5Tclose);
  if (!type.valid() || H5Tget_class(type.get()) != H5T_FLOAT) {
    (void)H5Eclear2(H5E_DEFAULT);
    return error(StatusCode::kDataLoss, file, "dataset " + path + " is not floating point");
  }
  Handle space(H5Dget_space(dataset.get()), H5Sclose);
  const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) {
    return error(StatusCode::kDataLoss, file,
                 "cannot read the shape of dataset " + path + ": " + hdf5_reason());
  }
  dims.assign(static_cast<std::size_t>(rank), 0);
  (void)H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  bool shape_ok = dims.size() == expected.size();
  for (std::size_t i = 0; shape_ok && i < dims.size(); ++i) {
    shape_ok = expected[i] == static_cast<hsize_t>(-1) || expected[i] == dims[i];
  }
  if (!shape_ok) {
    auto shape = [](const std::vector<hsize_t>& d) {
      std::string text = "(";
      for (std::size_t i = 0; i < d.size(); ++i) {
        text += (i ? ", " : "") +
                (d[i] == static_cast<hsize_t>(-1) ? std::string("any") : std::to_string(d[i]));
      }
      return text + ")";
    };
    return error(StatusCode::kDataLoss, file,
                 "dataset " + path + " has shape " + shape(dims) + ", expected " + shape(expected));
  }
  hsize_t count = 1;
  for (const hsize_t d : dims) {
    count *= d;
  }
  values.assign(count, 0.0);
  if (count > 0 &&
      H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) {
    return error(StatusCode::kDataLoss, file, "cannot read dataset " + path + ": " + hdf5_reason());
  }
  return {};
}

std::vector<Vec3> to_vec3(const std::vector<double>& xyz) {
  std::vector<Vec3> out(xyz.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  }
  return out;
}

}  // namespace

Result<LineHistory> read_line(const fs::path& file, std::string_view line) {
  if (line.empty() || line.find('/') != std::string_view::npos) {
    return Status(StatusCode::kInvalidArgument,
                  "line name \"" + std::string(line) + "\" must be non-empty and without '/'");
  }
  Result<Handle> handle = open_result(file);
  if (!handle.ok()) {
    return handle.status();
  }
  const hid_t f = handle->get();
  const std::string group = "/lines/" + std::string(line);
  if (H5Lexists(f, "/lines", H5P_DEFAULT) <= 0) {
    (void)H5Eclear2(H5E_DEFAULT);
    return error(StatusCode::kNotFound, file,
                 "has no /lines group, so no line " + std::string(line));
  }
  if (H5Lexists(f, group.c_str(), H5P_DEFAULT) <= 0) {
    (void)H5Eclear2(H5E_DEFAULT);
    Handle lines(H5Gopen2(f, "/lines", H5P_DEFAULT), H5Gclose);
    const std::string names = lines.valid() ? member_names(lines.get()) : std::string();
    return error(StatusCode::kNotFound, file,
                 "has no line " + std::string(line) + " (" + group +
                     "); its lines: " + (names.empty() ? std::string("none") : names));
  }

  constexpr hsize_t kAny = static_cast<hsize_t>(-1);
  LineHistory history;
  history.name = std::string(line);
  std::vector<hsize_t> dims;
  std::vector<double> values;
  Status s = read_doubles(f, file, group + "/time", {kAny}, dims, history.time);
  if (!s.ok()) {
    return s;
  }
  const hsize_t samples = dims[0];
  s = read_doubles(f, file, group + "/positions", {kAny, 3}, dims, values);
  if (!s.ok()) {
    return s;
  }
  const hsize_t points = dims[0];
  history.positions = to_vec3(values);
  s = read_doubles(f, file, group + "/requested_points", {points, 3}, dims, values);
  if (!s.ok()) {
    return s;
  }
  history.requested_points = to_vec3(values);
  s = read_doubles(f, file, group + "/displacement", {samples, points, 3}, dims, values);
  if (!s.ok()) {
    return s;
  }
  history.displacement.resize(values.size() / 3);
  for (std::size_t i = 0; i < history.displacement.size(); ++i) {
    history.displacement[i] = {values[3 * i], values[3 * i + 1], values[3 * i + 2]};
  }
  return history;
}

Result<double> read_model_attribute(const fs::path& file, std::string_view name) {
  Result<Handle> handle = open_result(file);
  if (!handle.ok()) {
    return handle.status();
  }
  const std::string attribute_name(name);
  const std::string what = "attribute /model " + attribute_name;
  if (H5Lexists(handle->get(), "/model", H5P_DEFAULT) <= 0) {
    (void)H5Eclear2(H5E_DEFAULT);
    return error(StatusCode::kDataLoss, file, "group /model is missing");
  }
  Handle model(H5Gopen2(handle->get(), "/model", H5P_DEFAULT), H5Gclose);
  if (!model.valid()) {
    return error(StatusCode::kDataLoss, file, "cannot open group /model: " + hdf5_reason());
  }
  if (H5Aexists(model.get(), attribute_name.c_str()) <= 0) {
    (void)H5Eclear2(H5E_DEFAULT);
    return error(StatusCode::kNotFound, file, what + " does not exist");
  }
  Handle attribute(H5Aopen(model.get(), attribute_name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!attribute.valid()) {
    return error(StatusCode::kDataLoss, file, "cannot open " + what + ": " + hdf5_reason());
  }
  Handle type(H5Aget_type(attribute.get()), H5Tclose);
  Handle space(H5Aget_space(attribute.get()), H5Sclose);
  const H5T_class_t type_class = type.valid() ? H5Tget_class(type.get()) : H5T_NO_CLASS;
  const hssize_t count = space.valid() ? H5Sget_simple_extent_npoints(space.get()) : -1;
  if ((type_class != H5T_FLOAT && type_class != H5T_INTEGER) || count != 1) {
    (void)H5Eclear2(H5E_DEFAULT);
    return error(StatusCode::kDataLoss, file, what + " is not a single number");
  }
  double value = 0;
  if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
    return error(StatusCode::kDataLoss, file, "cannot read " + what + ": " + hdf5_reason());
  }
  return value;
}

}  // namespace ldem
