// SPDX-License-Identifier: Apache-2.0
// HDF5 dimension scales (H5DS, the HDF5 high-level library): the time,
// component and distance axes of the probe and line records marked as the
// coordinates of the datasets that use them, so that netCDF-4 readers
// (xarray with h5netcdf, ncdump) see named dimensions with coordinates
// instead of phony ones.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

#include "common/status.hpp"

namespace ldem::hdf5 {

/// A dataset of the group and which of its dimensions a scale indexes.
struct ScaleUse {
  std::string dataset;
  unsigned dimension = 0;
};
/// Makes the 1-D dataset `scale` of `group` a dimension scale (named as the
/// dataset) and attaches it to each use's dimension.
Status attach_scale(hid_t group, const std::string& scale, const std::vector<ScaleUse>& uses);

}  // namespace ldem::hdf5
