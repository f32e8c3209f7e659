// SPDX-License-Identifier: Apache-2.0
// An owned HDF5 identifier (file, group, dataset, dataspace, type, property
// list), released with its matching H5?close: shared by the result writer
// and reader.
#pragma once

#include <hdf5.h>

#include <utility>

namespace ldem::hdf5 {

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept
      : id_(std::exchange(other.id_, hid_t{-1})), closer_(other.closer_) {}
  Handle& operator=(Handle&&) = delete;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { (void)close(); }

  bool valid() const { return id_ >= 0; }
  hid_t get() const { return id_; }
  /// Closes now; a negative result is an HDF5 error (the stack holds why).
  herr_t close() {
    const herr_t rc = id_ >= 0 ? closer_(id_) : 0;
    id_ = -1;
    return rc;
  }

 private:
  hid_t id_ = -1;
  Closer closer_;
};

}  // namespace ldem::hdf5
