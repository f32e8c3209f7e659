// SPDX-License-Identifier: Apache-2.0
#include "io/dimension_scales.hpp"

#include <hdf5_hl.h>

#include "io/hdf5_access.hpp"
#include "io/hdf5_handle.hpp"

namespace ldem::hdf5 {

Status attach_scale(hid_t group, const std::string& scale, const std::vector<ScaleUse>& uses) {
  const Handle s(H5Dopen2(group, scale.c_str(), H5P_DEFAULT), H5Dclose);
  if (!s.valid() || H5DSset_scale(s.get(), scale.c_str()) < 0) {
    return write_error("dimension scale " + scale);
  }
  for (const ScaleUse& use : uses) {
    const Handle d(H5Dopen2(group, use.dataset.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d.valid() || H5DSattach_scale(d.get(), s.get(), use.dimension) < 0) {
      return write_error("dimension scale " + scale + " of " + use.dataset);
    }
  }
  return {};
}

}  // namespace ldem::hdf5
