// SPDX-License-Identifier: Apache-2.0
// SHA-256 of a file, for the integrity check of fetched results.
#pragma once

#include <filesystem>

#include "common/status.hpp"

namespace ldem::server {

/// The lower-case hex SHA-256 of the file's bytes.
Result<std::string> sha256_of_file(const std::filesystem::path& path);

}  // namespace ldem::server
