// SPDX-License-Identifier: Apache-2.0
// Bitwise comparison of two HDF5 files (HDF5 C API): every dataset and every
// attribute of every object, by path, with its type, shape and bytes.
#pragma once

#include <hdf5.h>
#include <hdf5_hl.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace ldem::testing {

/// Each dataset (key "/group/name") and attribute (key "/group@name") of a
/// file, as a string of its type class, element size, shape and raw bytes
/// (variable-length strings by their text), so that equal strings mean
/// bitwise equal contents.
struct Hdf5Contents {
  std::map<std::string, std::string> entries;
  std::string error;  // non-empty when the file could not be read
};

namespace detail {

inline std::string describe(hid_t type, hid_t space) {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "x" + std::string.
  std::string out = "class ";
  out += std::to_string(int(H5Tget_class(type)));
  out += " size ";
  out += std::to_string(H5Tget_size(type));
  out += " dims";
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank > 0 ? rank : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  for (hsize_t d : dims) {
    out += ' ';
    out += std::to_string(d);
  }
  out += ": ";
  return out;
}

/// Reads a dataset (is_attribute false) or attribute into its description.
inline std::string read_object(hid_t id, bool is_attribute) {
  const hid_t type = is_attribute ? H5Aget_type(id) : H5Dget_type(id);
  const hid_t space = is_attribute ? H5Aget_space(id) : H5Dget_space(id);
  std::string out = describe(type, space);
  const auto points = std::size_t(H5Sget_simple_extent_npoints(space));
  if (H5Tis_variable_str(type) > 0) {
    std::vector<char*> strings(points, nullptr);
    const herr_t rc = is_attribute
                          ? H5Aread(id, type, strings.data())
                          : H5Dread(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, strings.data());
    if (rc < 0) out += "<unreadable>";
    for (char* s : strings) out += std::string(s ? s : "<null>") + '\0';
    if (rc >= 0 && points > 0) H5Dvlen_reclaim(type, space, H5P_DEFAULT, strings.data());
  } else {
    std::string bytes(points * H5Tget_size(type), '\0');
    const herr_t rc = bytes.empty() ? 0
                      : is_attribute
                          ? H5Aread(id, type, bytes.data())
                          : H5Dread(id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    out += rc < 0 ? std::string("<unreadable>") : bytes;
  }
  H5Sclose(space);
  H5Tclose(type);
  return out;
}

struct VisitState {
  Hdf5Contents* contents;
  std::string object_path;
};

/// The names of the dimension scales attached to dimension `dim` of a dataset.
inline std::vector<std::string> scale_names(hid_t dataset, unsigned dim) {
  std::vector<std::string> names;
  H5DSiterate_scales(
      dataset, dim, nullptr,
      [](hid_t, unsigned, hid_t scale, void* out) -> herr_t {
        char name[256] = {};
        H5DSget_scale_name(scale, name, sizeof name);
        static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

/// The dimension scales' bookkeeping holds object references, whose bytes are
/// file addresses (and, read as variable-length data, memory pointers): a
/// dataset's DIMENSION_LIST is described by the names of the scales on each
/// dimension, a scale's REFERENCE_LIST by how many dimensions it indexes.
inline std::string describe_scales(hid_t location, const char* name) {
  if (std::string(name) == "REFERENCE_LIST") {
    const hid_t attribute = H5Aopen(location, name, H5P_DEFAULT);
    const hid_t space = H5Aget_space(attribute);
    const std::string out = "scale of " + std::to_string(H5Sget_simple_extent_npoints(space));
    H5Sclose(space);
    H5Aclose(attribute);
    return out;
  }
  std::string out = "scales";
  const hid_t space = H5Dget_space(location);
  const int rank = H5Sget_simple_extent_ndims(space);
  H5Sclose(space);
  for (int d = 0; d < rank; ++d) {
    out += " |";
    for (const std::string& scale : scale_names(location, unsigned(d))) out += " " + scale;
  }
  return out;
}

inline herr_t visit_attribute(hid_t location, const char* name, const H5A_info_t*, void* data) {
  auto* state = static_cast<VisitState*>(data);
  if (std::string(name) == "DIMENSION_LIST" || std::string(name) == "REFERENCE_LIST") {
    state->contents->entries[state->object_path + "@" + name] = describe_scales(location, name);
    return 0;
  }
  const hid_t attribute = H5Aopen(location, name, H5P_DEFAULT);
  state->contents->entries[state->object_path + "@" + name] =
      attribute >= 0 ? read_object(attribute, true) : "<unopenable>";
  if (attribute >= 0) H5Aclose(attribute);
  return 0;
}

inline void read_attributes(hid_t object, const std::string& path, Hdf5Contents& contents) {
  VisitState state{&contents, path};
  hsize_t index = 0;
  H5Aiterate2(object, H5_INDEX_NAME, H5_ITER_INC, &index, visit_attribute, &state);
}

inline herr_t visit_link(hid_t group, const char* name, const H5L_info_t*, void* data) {
  auto* contents = static_cast<Hdf5Contents*>(data);
  const std::string path = std::string("/") + name;
  const hid_t object = H5Oopen(group, name, H5P_DEFAULT);
  if (object < 0) {
    contents->entries[path] = "<unopenable>";
    return 0;
  }
  if (H5Iget_type(object) == H5I_DATASET) contents->entries[path] = read_object(object, false);
  read_attributes(object, path, *contents);
  H5Oclose(object);
  return 0;
}

}  // namespace detail

inline Hdf5Contents read_hdf5_contents(const std::filesystem::path& path) {
  Hdf5Contents contents;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) {
    contents.error = "cannot open " + path.string();
    return contents;
  }
  detail::read_attributes(file, "", contents);
  H5Lvisit(file, H5_INDEX_NAME, H5_ITER_INC, detail::visit_link, &contents);
  H5Fclose(file);
  return contents;
}

/// The keys that differ between two files (present in one only, or with other
/// contents), leaving out the keys in `ignored` (e.g. "@created").
inline std::vector<std::string> hdf5_differences(const std::filesystem::path& a,
                                                 const std::filesystem::path& b,
                                                 const std::set<std::string>& ignored) {
  const Hdf5Contents ca = read_hdf5_contents(a), cb = read_hdf5_contents(b);
  if (!ca.error.empty() || !cb.error.empty()) return {ca.error + " " + cb.error};
  std::vector<std::string> out;
  for (const auto& [key, value] : ca.entries) {
    if (ignored.count(key)) continue;
    const auto it = cb.entries.find(key);
    if (it == cb.entries.end()) {
      out.push_back(key + " (only in " + a.filename().string() + ")");
    } else if (it->second != value) {
      out.push_back(key);
    }
  }
  for (const auto& [key, value] : cb.entries) {
    if (!ignored.count(key) && !ca.entries.count(key)) {
      out.push_back(key + " (only in " + b.filename().string() + ")");
    }
  }
  return out;
}

}  // namespace ldem::testing
